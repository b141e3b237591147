"""Tiles in, one image out, through OpenImageIO: the tiles are the files `raio render --crop`
wrote (EXR float with its AOV channels, or PNG 8-bit sRGB), pasted byte for byte into a
frame-sized buffer, so the stitched image holds exactly the single-machine render's values."""

import os
import tempfile
import threading

from raio_farm.errors import FarmError, one_line

# OpenImageIO and NumPy take a third of a second or more to import: they are loaded when the
# first tile is, or by preload() on a thread while the first tiles render.


def _libs():
    import numpy
    import OpenImageIO

    return numpy, OpenImageIO


def preload():
    threading.Thread(target=_libs, name="raio-farm-import", daemon=True).start()


def read_tile(path, expect_w, expect_h):
    """(channel names, pixels h x w x c in the file's own type: float32 or uint8), plus the
    tile's data window origin in the full image (EXR) or None (PNG)."""
    np, oiio = _libs()
    inp = oiio.ImageInput.open(path)
    if not inp:
        raise FarmError(path, "cannot read tile: " + one_line(oiio.geterror()))
    try:
        spec = inp.spec()
        if (spec.width, spec.height) != (expect_w, expect_h):
            raise FarmError(path, "tile is %dx%d, expected %dx%d" % (spec.width, spec.height, expect_w, expect_h))
        fmt = "uint8" if spec.format == oiio.UINT8 else "float"
        px = inp.read_image(0, 0, 0, spec.nchannels, fmt)
        if px is None:
            raise FarmError(path, "cannot read tile pixels: " + one_line(inp.geterror()))
        origin = (spec.x, spec.y) if path.lower().endswith(".exr") else None
        return tuple(spec.channelnames), np.asarray(px).reshape(spec.height, spec.width, spec.nchannels), origin
    finally:
        inp.close()


class Canvas:
    """One frame's pixels for `region` of a full_w x full_h image."""

    def __init__(self, region, full_w, full_h, ext):
        self.region, self.full_w, self.full_h, self.ext = region, full_w, full_h, ext
        self.channels = None
        self.px = None

    def paste(self, rect, channels, px):
        np, _ = _libs()
        if self.px is None:
            self.channels = channels
            self.px = np.zeros((self.region.h, self.region.w, len(channels)), dtype=px.dtype)
        elif channels != self.channels or px.dtype != self.px.dtype:
            raise FarmError("tile " + rect.text(), "has channels %s, other tiles %s" % (channels, self.channels))
        y, x = rect.y0 - self.region.y0, rect.x0 - self.region.x0
        self.px[y : y + rect.h, x : x + rect.w, :] = px

    def write(self, path):
        """Through an exclusive temporary beside path, renamed onto it once complete. EXR:
        the region is the data window inside the full display window (oiiotool and Nuke place
        it); PNG: the region's pixels."""
        _, oiio = _libs()
        exr = self.ext == ".exr"
        r = self.region
        spec = oiio.ImageSpec(r.w, r.h, len(self.channels), oiio.FLOAT if exr else oiio.UINT8)
        spec.channelnames = self.channels
        spec.attribute("oiio:ColorSpace", "Linear" if exr else "sRGB")
        if exr:
            spec.x, spec.y = r.x0, r.y0
            spec.full_x, spec.full_y = 0, 0
            spec.full_width, spec.full_height = self.full_w, self.full_h
        folder = os.path.dirname(os.path.abspath(path))
        name = os.path.basename(path)
        fd, tmp = tempfile.mkstemp(prefix="." + os.path.splitext(name)[0] + ".", suffix=".tmp" + self.ext, dir=folder)
        os.close(fd)
        try:
            out = oiio.ImageOutput.create(tmp)
            if not out:
                raise FarmError(path, "OpenImageIO cannot write this format: " + one_line(oiio.geterror()))
            ok = out.open(tmp, spec) and out.write_image(self.px)
            err = "" if ok else out.geterror()
            ok = out.close() and ok
            if not ok:
                raise FarmError(path, one_line(err) or "write failed")
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(tmp, 0o666 & ~umask)  # as raio's own files, not mkstemp's 0600
            os.replace(tmp, path)
        except BaseException:
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise
