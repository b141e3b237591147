#!/usr/bin/env python3
"""The benchmarks' own Python environment: a venv with the peers Raio is raced against, pinned.

    python3 tools/bench_venv.py            create or update it; print where Embree 4 lies
    python3 tools/bench_venv.py --path     print the venv's folder only

The venv lives in $RAIO_BENCH_VENV, else ~/.cache/raio-bench/venv ($XDG_CACHE_HOME honoured),
outside the build tree so a clean build keeps it. Raio never depends on it: only
tools/bench_embree (its Embree 4 column, loaded with dlopen from the embreex wheel) and
tools/bench_mitsuba.py use it.
"""
import argparse
import glob
import os
import subprocess
import sys
from pathlib import Path

# The peers, pinned: figures are only comparable against the same versions.
PINS = ["embreex==4.4.0.post1", "mitsuba==3.9.1", "drjit==1.5.0"]


def venv_dir() -> Path:
    if os.environ.get("RAIO_BENCH_VENV"):
        return Path(os.environ["RAIO_BENCH_VENV"])
    cache = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(cache) / "raio-bench" / "venv"


def python_of(venv: Path) -> Path:
    return venv / "bin" / "python3"


def installed(venv: Path) -> bool:
    """True when every pin is installed at its version (checked without importing them)."""
    py = python_of(venv)
    if not py.exists():
        return False
    check = ("import importlib.metadata as m, sys\n"
             "pins = sys.argv[1:]\n"
             "ok = all(m.version(p.split('==')[0]) == p.split('==')[1] for p in pins)\n"
             "sys.exit(0 if ok else 1)\n")
    try:
        return subprocess.run([str(py), "-c", check, *PINS], capture_output=True).returncode == 0
    except OSError:
        return False


def ensure() -> Path:
    """Creates the venv and installs the pins if needed; returns the venv's folder."""
    venv = venv_dir()
    if installed(venv):
        return venv
    print(f"bench_venv: installing {' '.join(PINS)} into {venv}", file=sys.stderr)
    venv.parent.mkdir(parents=True, exist_ok=True)
    if not python_of(venv).exists():
        subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    subprocess.run([str(python_of(venv)), "-m", "pip", "install", "-q", "--disable-pip-version-check", *PINS],
                   check=True)
    if not installed(venv):
        sys.exit(f"bench_venv: {venv}: the pinned packages did not install")
    return venv


def embree4_library(venv: Path) -> str:
    libs = sorted(glob.glob(str(venv / "lib" / "python3*" / "site-packages" / "embreex.libs" / "libembree4*.so*")))
    return libs[0] if libs else ""


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--path", action="store_true", help="print the venv's folder and exit (creates nothing)")
    a = ap.parse_args()
    if a.path:
        print(venv_dir())
        return 0
    try:
        venv = ensure()
    except subprocess.CalledProcessError as e:
        print(f"bench_venv: {' '.join(map(str, e.cmd))} failed (exit {e.returncode})", file=sys.stderr)
        return 1
    lib = embree4_library(venv)
    print(f"venv: {venv}")
    print(f"embree4: {lib or 'not found in the embreex wheel'}")
    return 0 if lib else 1


if __name__ == "__main__":
    sys.exit(main())
