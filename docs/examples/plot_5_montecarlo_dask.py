"""
Monte Carlo on a dask cluster
=============================

:func:`fdlab.reliability.run_study` runs on any :class:`concurrent.futures.Executor`; a dask
cluster provides one with ``Client.get_executor()`` (``pip install "fdlab[cluster]"``).
Run ``i`` draws its unit from ``SeedSequence(seed).spawn(N)[i]``, so the lives are the same
on one core, on a local cluster or on a remote one. Here a small local cluster runs the
paper's internal randomness (Fig. 12: random ``m`` and ``b``) with the full model (fdlab's
vectorised exact integrator of the lives). For a remote cluster, pass its scheduler's
address to ``Client`` instead.
"""

# %%
# The workers are separate processes, so a script guards its entry point (they import it).
import matplotlib.pyplot as plt
import numpy as np
from dask.distributed import Client, LocalCluster

import fdlab as fd


def lives_on_cluster(runs: int, seed: int) -> fd.reliability.MonteCarloResult:
    """Run the study on a local two-worker dask cluster."""
    study = fd.reliability.paper_study("internal")
    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            return fd.reliability.run_study(
                study, runs=runs, rng=seed, model="full", executor=client.get_executor()
            )


if __name__ == "__main__":
    on_dask = lives_on_cluster(runs=40, seed=12)
    here = fd.reliability.run_study(
        fd.reliability.paper_study("internal"), 40, 12, model="full", jobs=1
    )
    same = np.array_equal(on_dask.failure_time_h, here.failure_time_h)
    print(f"identical lives on the cluster and in this process: {same}")

    lives = on_dask.failure_time_h
    print(f"{lives.size} lives: mean {lives.mean():.1f} h, std {lives.std(ddof=1):.1f} h")
    fig, ax = plt.subplots(figsize=(6, 3.5), layout="constrained")
    ax.hist(lives, bins=10)
    ax.set_xlabel("failure time [h]")
    ax.set_ylabel("units")
    plt.show()
