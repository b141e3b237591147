"""The client's raio: where it is and the version line every worker's raio must match."""

import os
import shutil
import subprocess

from raio_farm.errors import FarmError, one_line


def find_client_raio(explicit):
    cand = explicit or os.environ.get("RAIO_FARM_RAIO") or shutil.which("raio")
    if not cand:
        raise FarmError("--raio", "no raio executable found (give --raio PATH or put raio on PATH)")
    if not os.path.isfile(cand) or not os.access(cand, os.X_OK):
        raise FarmError(cand, "not an executable raio")
    return os.path.abspath(cand)


def client_version(raio):
    try:
        out = subprocess.run([raio, "--version"], capture_output=True, text=True, timeout=60)
    except OSError as e:
        raise FarmError(raio, "cannot run raio: %s" % e.strerror) from None
    line = out.stdout.strip().splitlines()[0] if out.stdout.strip() else ""
    if out.returncode != 0 or not line:
        raise FarmError(raio, "'--version' failed: %s" % one_line(out.stderr or out.stdout))
    return line
