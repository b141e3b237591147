"""The one error raio-farm prints: where (a file, an option, a tile) and what went wrong."""


class FarmError(Exception):
    def __init__(self, where, what):
        super().__init__("%s: %s" % (where, what) if where else what)
        self.where = where


def one_line(text):
    """Error text from raio, Dask or the OS as one line."""
    text = str(text).strip()
    lines = [l.strip() for l in text.splitlines() if l.strip()]
    return " ".join(lines) if lines else text
