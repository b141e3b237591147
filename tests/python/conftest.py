"""Each run's temporary folders carry its process id: two checkouts may test at once on one
machine, and pytest's shared numbered folders would let one run's clean-up meet the other's."""

import os
import shutil
import tempfile


def pytest_configure(config):
    if config.option.basetemp is None:
        config.option.basetemp = os.path.join(tempfile.gettempdir(), f"raio-python-tests-{os.getpid()}")
        config.raio_own_basetemp = True


def pytest_sessionfinish(session, exitstatus):
    # A failed run keeps its folders to be looked at.
    if exitstatus == 0 and getattr(session.config, "raio_own_basetemp", False):
        shutil.rmtree(session.config.option.basetemp, ignore_errors=True)
