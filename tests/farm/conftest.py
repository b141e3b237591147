"""One Dask LocalCluster of 2 single-threaded worker processes per test module that asks for
it (start-up costs seconds). The workers run in this process's environment without raio-farm
on their Python path: the task code must travel with the tasks."""

import logging
import os
import shutil
import tempfile

import pytest


def pytest_configure(config):
    # Two checkouts may test at once on one machine: each run's folders carry its process id
    # (pytest's shared numbered folders would let one run's clean-up meet the other's files).
    if config.option.basetemp is None:
        config.option.basetemp = os.path.join(tempfile.gettempdir(), f"raio-farm-tests-{os.getpid()}")
        config.raio_own_basetemp = True


def pytest_sessionfinish(session, exitstatus):
    # A failed run keeps its folders to be looked at.
    if exitstatus == 0 and getattr(session.config, "raio_own_basetemp", False):
        shutil.rmtree(session.config.option.basetemp, ignore_errors=True)


class Cluster:
    def __init__(self, local, client, folder):
        self.local, self.client, self.folder = local, client, folder
        self.address = local.scheduler_address

    def pids(self):
        return self.client.run(os.getpid)

    def local_dirs(self):
        from distributed import get_worker

        return self.client.run(lambda: get_worker().local_directory)

    def wait_for_two(self):
        self.client.wait_for_workers(2, timeout=60)


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    from distributed import Client, LocalCluster

    folder = tmp_path_factory.mktemp("workers")
    lc = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=logging.CRITICAL, local_directory=str(folder))
    client = Client(lc)
    for name in ("distributed", "tornado"):
        logging.getLogger(name).setLevel(logging.CRITICAL)
    try:
        yield Cluster(lc, client, folder)
    finally:
        client.close()
        lc.close()
