"""--checkpoint DIR: every finished tile is kept as the file its worker sent, under a key of
everything that decides its pixels (scene content, raio version, options, tile grid), so a
rerun after a crash renders only what is missing, and a changed command never reuses a tile."""

import hashlib
import json
import os
import tempfile

from raio_farm.errors import FarmError


class Checkpoint:
    def __init__(self, root, job):
        """job: a JSON-able description of one frame; its hash names the frame's folder."""
        self.root = root
        key = hashlib.sha256(json.dumps(job, sort_keys=True).encode()).hexdigest()[:20]
        self.dir = os.path.join(root, key)
        try:
            os.makedirs(self.dir, exist_ok=True)
            desc = os.path.join(self.dir, "job.json")
            if not os.path.exists(desc):
                self._write(desc, (json.dumps(job, indent=2, sort_keys=True) + "\n").encode())
        except OSError as e:
            raise FarmError(root, "cannot use as checkpoint folder: %s" % e.strerror) from None

    def tile_path(self, rect, ext):
        return os.path.join(self.dir, "tile-%d-%d-%d-%d%s" % (rect.x0, rect.y0, rect.x1, rect.y1, ext))

    def has(self, rect, ext):
        return os.path.isfile(self.tile_path(rect, ext))

    def save(self, rect, ext, data):
        path = self.tile_path(rect, ext)
        self._write(path, data)
        return path

    def drop(self, rect, ext):
        try:
            os.unlink(self.tile_path(rect, ext))
        except FileNotFoundError:
            pass

    @staticmethod
    def _write(path, data):
        fd, tmp = tempfile.mkstemp(prefix=".part-", dir=os.path.dirname(path))
        try:
            with os.fdopen(fd, "wb") as f:
                f.write(data)
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, path)
        except BaseException:
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise
