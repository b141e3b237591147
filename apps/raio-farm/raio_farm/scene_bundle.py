"""The files a scene needs, for workers that have none of the client's disks: the glTF/GLB
file and every external buffer and image it names, keyed by a content hash. Built-in and
generated scenes (paper:f9, gen:sphere:N) need no files."""

import hashlib
import json
import os
import struct
from urllib.parse import unquote

from raio_farm.errors import FarmError

BUILTIN_PREFIXES = ("paper:", "gen:")


# Where a file given to an option (--environment FILE) sits inside a bundle, and how a task's
# arguments name the bundle's folder on the worker.
EXTRA_DIR = "_options"
BUNDLE_TOKEN = "@raio-farm-bundle@"


class SceneBundle:
    def __init__(self, spec, main=None, files=None):
        self.spec = spec  # what the user named
        self.main = main  # file name of the glTF/GLB inside the bundle; None: built-in
        self.files = files or {}  # relative path -> bytes
        self.hash = None
        self.rehash()

    def rehash(self):
        self.hash = _content_hash(self.files) if self.files else None

    @property
    def builtin(self):
        """Nothing to send: a built-in or generated scene and no option files."""
        return not self.files

    def add_option_file(self, flag, path):
        """Ships the file an option names (--environment FILE); returns the value the task's
        raio gets, which the worker turns into the path of its copy."""
        if not os.path.isfile(path):
            raise FarmError(flag, "%s: file not found" % path)
        rel = "%s/%s/%s" % (EXTRA_DIR, flag.lstrip("-"), os.path.basename(path))
        with open(path, "rb") as f:
            self.files[rel] = f.read()
        self.rehash()
        return BUNDLE_TOKEN + "/" + rel

    def task_ref(self):
        """How a task names the scene."""
        if self.builtin:
            return {"spec": self.spec}
        return {"hash": self.hash, "main": self.main, "spec": self.spec}

    def size(self):
        return sum(len(b) for b in self.files.values())

    def identity(self):
        return self.spec if self.builtin else "%s sha256:%s" % (self.main or self.spec, self.hash)


def _content_hash(files):
    h = hashlib.sha256()
    for rel in sorted(files):
        h.update(rel.encode() + b"\0" + hashlib.sha256(files[rel]).digest())
    return h.hexdigest()


def _gltf_json(path, data):
    if data[:4] == b"glTF":
        if len(data) < 20:
            raise FarmError(path, "truncated GLB header")
        length, ctype = struct.unpack_from("<II", data, 12)
        if ctype != 0x4E4F534A:  # 'JSON'
            raise FarmError(path, "the GLB's first chunk is not JSON")
        text = data[20 : 20 + length]
    else:
        text = data
    try:
        return json.loads(text.decode("utf-8"))
    except (UnicodeDecodeError, ValueError) as e:
        raise FarmError(path, "not valid glTF JSON (%s)" % e) from None


def _uris(doc):
    for kind in ("buffers", "images"):
        items = doc.get(kind) if isinstance(doc, dict) else None
        for i, item in enumerate(items if isinstance(items, list) else []):
            uri = item.get("uri") if isinstance(item, dict) else None
            if isinstance(uri, str) and not uri.startswith("data:"):
                yield kind[:-1], i, uri


def bundle_scene(spec):
    """Reads the scene's files. Raises FarmError naming the file for anything missing or
    outside the scene's folder (the farm ships only what lies beside the scene)."""
    if spec.startswith(BUILTIN_PREFIXES):
        return SceneBundle(spec)
    if not os.path.exists(spec):
        raise FarmError(spec, "file not found")
    if os.path.isdir(spec):
        raise FarmError(spec, "is a folder, not a glTF/GLB file")
    with open(spec, "rb") as f:
        data = f.read()
    main = os.path.basename(spec)
    files = {main: data}
    base = os.path.dirname(os.path.abspath(spec))
    for kind, index, uri in _uris(_gltf_json(spec, data)):
        rel = unquote(uri)
        label = "%s %d uri '%s'" % (kind, index, uri)
        if ":" in rel.split("/")[0] or os.path.isabs(rel) or ".." in rel.replace("\\", "/").split("/"):
            raise FarmError(spec, "%s is outside the scene's folder; raio-farm ships only the files beside the scene" % label)
        path = os.path.join(base, rel)
        if not os.path.isfile(path):
            if kind == "image":
                continue  # raio never decodes images; a missing one changes nothing it renders
            raise FarmError(spec, "%s: file not found (looked for %s)" % (label, path))
        with open(path, "rb") as f:
            files[os.path.normpath(rel)] = f.read()
    return SceneBundle(spec, main, files)
