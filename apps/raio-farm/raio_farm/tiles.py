"""Cutting a frame region into tiles, and the crop options raio-farm reads itself (the same
rules and messages as `raio render --crop` / `--crop-window`)."""

import re

from raio_farm.errors import FarmError


class Rect:
    """Pixel bounds, half-open, in the full image's coordinates."""

    __slots__ = ("x0", "y0", "x1", "y1")

    def __init__(self, x0, y0, x1, y1):
        self.x0, self.y0, self.x1, self.y1 = int(x0), int(y0), int(x1), int(y1)

    @property
    def w(self):
        return self.x1 - self.x0

    @property
    def h(self):
        return self.y1 - self.y0

    def crop_arg(self):
        return "%d,%d,%d,%d" % (self.x0, self.y0, self.x1, self.y1)

    def text(self):
        return "%dx%d+%d+%d" % (self.w, self.h, self.x0, self.y0)

    def __eq__(self, o):
        return (self.x0, self.y0, self.x1, self.y1) == (o.x0, o.y0, o.x1, o.y1)

    def __repr__(self):
        return "Rect(%s)" % self.crop_arg()


def cut(region, tile):
    """Row-major tiles of at most tile x tile pixels covering region; the last column and row
    take what is left."""
    out = []
    for y in range(region.y0, region.y1, tile):
        for x in range(region.x0, region.x1, tile):
            out.append(Rect(x, y, min(x + tile, region.x1), min(y + tile, region.y1)))
    return out


def _fields(flag, text, form):
    parts = text.split(",")
    if len(parts) != 4:
        raise FarmError(flag, "expected %s (four comma-separated numbers), got '%s'" % (form, text))
    return parts


def parse_crop(text, width, height):
    flag = "--crop"
    v = []
    for f in _fields(flag, text, "X0,Y0,X1,Y1"):
        if not f.isdigit() or not f.isascii():
            raise FarmError(flag, "'%s' is not a non-negative integer" % f)
        v.append(int(f))
    if v[0] >= v[2] or v[1] >= v[3]:
        raise FarmError(flag, "%s is empty or reversed (X0 < X1 and Y0 < Y1 are needed; the bounds are half-open)" % text)
    if v[2] > width or v[3] > height:
        raise FarmError(flag, "%s lies outside the %dx%d image" % (text, width, height))
    return Rect(*v)


_DECIMAL = re.compile(r"^-?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$")


def parse_crop_window(text, width, height):
    """pbrt's rule, in float32 as raio (and pbrt) compute it: pixels ceil(W * fx0) .. ceil(W * fx1)."""
    import numpy as np  # only for crop windows: the farm's start need not wait for NumPy

    flag = "--crop-window"
    v = []
    for f in _fields(flag, text, "FX0,FX1,FY0,FY1"):
        if not _DECIMAL.match(f):
            raise FarmError(flag, "'%s' is not a number" % f)
        x = np.float32(float(f))
        if not (x >= 0 and x <= 1):
            raise FarmError(flag, "'%s' is outside [0, 1]" % f)
        v.append(x)
    if v[0] >= v[1] or v[2] >= v[3]:
        raise FarmError(flag, "%s is empty or reversed (FX0 < FX1 and FY0 < FY1 are needed)" % text)

    def px(side, t):
        return int(np.ceil(np.float32(side) * t))

    r = Rect(px(width, v[0]), px(height, v[2]), px(width, v[1]), px(height, v[3]))
    if r.w <= 0 or r.h <= 0:
        raise FarmError(flag, "%s holds no pixel of the %dx%d image" % (text, width, height))
    return r
