"""One Dask LocalCluster of 2 single-threaded worker processes per test module that asks for
it (start-up costs seconds). The workers run in this process's environment without raio-farm
on their Python path: the task code must travel with the tasks."""

import logging
import os
import sys

import pytest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from pytest_basetemp import per_process_basetemp  # noqa: E402

pytest_configure, pytest_sessionfinish = per_process_basetemp("raio-farm-tests")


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
