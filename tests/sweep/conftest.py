import pytest


@pytest.fixture(scope="package")
def cluster():
    """A real two-worker Dask LocalCluster (processes, one thread each), shared by the tests.

    The one ``hdtorque sweep`` starts (``engine.local_cluster``, with its Dask settings).
    """
    from hdtorque.sweep.engine import local_cluster

    with local_cluster(2) as c:
        yield c


@pytest.fixture
def address(cluster):
    return cluster.scheduler_address


#: A short run: 3 revolutions, the last 2 averaged.
SHORT = ["scenario.revolutions=3"]
