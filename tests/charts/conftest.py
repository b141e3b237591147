"""Each run's temporary folders carry its process id (tests/support/pytest_basetemp.py)."""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from pytest_basetemp import per_process_basetemp  # noqa: E402

pytest_configure, pytest_sessionfinish = per_process_basetemp("raio-charts-tests")
