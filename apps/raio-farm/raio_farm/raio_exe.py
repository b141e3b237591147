"""The client's raio: the one its preflight runs and whose version every worker must match."""

import os
import shutil

from raio_farm.errors import FarmError


def find_client_raio(explicit):
    cand = explicit or os.environ.get("RAIO_FARM_RAIO") or shutil.which("raio")
    if not cand:
        raise FarmError("--raio", "no raio executable found (give --raio PATH or put raio on PATH)")
    if not os.path.isfile(cand) or not os.access(cand, os.X_OK):
        raise FarmError(cand, "not an executable raio")
    return os.path.abspath(cand)
