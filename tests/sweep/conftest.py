import logging

import pytest


@pytest.fixture(scope="package")
def cluster():
    """A real two-worker Dask LocalCluster (processes, one thread each), shared by the tests."""
    from distributed import LocalCluster

    c = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                     silence_logs=logging.ERROR)
    yield c
    c.close()


@pytest.fixture
def address(cluster):
    return cluster.scheduler_address


#: A short run: 3 revolutions, the last 2 averaged.
SHORT = ["scenario.revolutions=3"]
