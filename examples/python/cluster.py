"""The Dask client of examples/python/fleet.py and montecarlo.py: a running cluster's address,
or a ``LocalCluster`` started here.

The local cluster is by default one worker with ``workers`` threads inside this process:
``sextant.ins`` and ``sextant.simulate`` release the GIL for their whole run, so threads run
them in parallel, and such a cluster starts in well under a second, where worker processes
each import Python, numpy, dask and sextant first and take a nanny each (docs/scale-out.md has
the measurements). ``processes=True`` starts ``workers`` single-threaded worker processes
instead, as a cluster of several machines would run them.
"""

from __future__ import annotations

import contextlib


@contextlib.contextmanager
def connect(scheduler: str | None = None, workers: int = 2, processes: bool = False):
    """A ``dask.distributed.Client`` of the cluster at ``scheduler``, or of a ``LocalCluster``
    of ``workers`` threads (``processes``: single-threaded worker processes) that is closed on
    leaving. The workers' statistical profiler is off: it takes the GIL every 10 ms and the
    tasks do not need it."""
    import dask
    from dask.distributed import Client, LocalCluster

    with dask.config.set({"distributed.worker.profile.enabled": False}):
        if scheduler:
            with Client(scheduler) as client:
                yield client
            return
        if processes:
            shape = {"n_workers": workers, "threads_per_worker": 1, "processes": True}
        else:
            shape = {"n_workers": 1, "threads_per_worker": workers, "processes": False}
        with LocalCluster(dashboard_address=None, **shape) as cluster, Client(cluster) as client:
            yield client
