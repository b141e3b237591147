"""Per-process temporary folders for the pytest suites run through CTest (tests/farm,
tests/python, tests/charts): two checkouts may test at once on one machine, and pytest's shared
numbered folders would let one run's clean-up meet the other's files. A failed run keeps its
folders to be looked at."""

import os
import shutil
import tempfile


def per_process_basetemp(prefix):
    """The pytest_configure and pytest_sessionfinish hooks a conftest.py exports."""

    def pytest_configure(config):
        if config.option.basetemp is None:
            config.option.basetemp = os.path.join(tempfile.gettempdir(), f"{prefix}-{os.getpid()}")
            config.raio_own_basetemp = True

    def pytest_sessionfinish(session, exitstatus):
        if exitstatus == 0 and getattr(session.config, "raio_own_basetemp", False):
            shutil.rmtree(session.config.option.basetemp, ignore_errors=True)

    return pytest_configure, pytest_sessionfinish
