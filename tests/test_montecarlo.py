"""Tests of the Monte Carlo runner and of the vectorised full-model integrator."""

from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from scipy import stats

from fdlab import inputs
from fdlab.fleet import lives as lockstep
from fdlab.params import PAPER
from fdlab.reliability.montecarlo import load, run_seed, run_study
from fdlab.reliability.sampling import Study, paper_study
from fdlab.simulation import simulate


@pytest.mark.parametrize(
    ("schedule", "expected_h"), [(inputs.step(20.0), 300.0), (inputs.square(20.0, 1e4, 10.0), 96.5)]
)
def test_lockstep_matches_the_segmentwise_solver(schedule, expected_h):
    ref = simulate(schedule, PAPER, rtol=1e-10, atol=1e-10).failure_time
    ft, _ = lockstep.full_lives([PAPER], [schedule])
    assert ft[0] == pytest.approx(ref, rel=5e-5)
    assert ft[0] / 3600 == pytest.approx(expected_h, rel=3e-3)


def test_lockstep_random_units_match_simulate():
    st = paper_study("both")
    units = [st.draw(run_seed(3, i)) for i in range(6)]
    ft, _ = lockstep.full_lives([u[0] for u in units], [u[1] for u in units])
    ref = [simulate(u[1], u[0]).failure_time for u in units]
    np.testing.assert_allclose(ft, ref, rtol=5e-5)


def test_serial_and_parallel_give_identical_failure_times():
    st = paper_study("both")
    serial = run_study(st, 12, 5, jobs=1, chunk_size=3)
    parallel = run_study(st, 12, 5, jobs=2, chunk_size=3)
    threads = run_study(st, 12, 5, executor=ThreadPoolExecutor(3), chunk_size=3)
    np.testing.assert_array_equal(serial.failure_time, parallel.failure_time)
    np.testing.assert_array_equal(serial.failure_time, threads.failure_time)
    for k in serial.params:
        np.testing.assert_array_equal(serial.params[k], parallel.params[k])
    # chunking only regroups elementwise arithmetic
    np.testing.assert_allclose(
        run_study(st, 12, 5, jobs=1, chunk_size=12).failure_time, serial.failure_time, rtol=1e-12
    )


def test_a_run_that_raises_in_a_worker_is_reported_and_others_finish():
    st = Study("fixed", distributions={"J2": stats.norm(0.2, 0.15)}, nonpositive="fail")
    res = run_study(st, 16, 2, jobs=2, chunk_size=4)
    bad = res.status == "error"
    assert 0 < bad.sum() < 16
    assert np.all(np.isfinite(res.failure_time[~bad]))
    reasons = {e["run"]: e for e in res.errors}
    assert set(reasons) == set(np.nonzero(bad)[0])
    e = next(iter(reasons.values()))
    assert e["seed"] == 2 and e["spawn_key"] == [e["run"]] and "J2" in e["reason"]
    # the recorded seed reproduces the failure
    with pytest.raises(ValueError, match="J2"):
        st.draw(run_seed(e["seed"], e["run"]))


def test_physics_of_a_small_study_and_save_load(tmp_path):
    res = run_study(paper_study("internal"), 8, 1, jobs=1)
    assert np.all(res.status == "failed")
    # D̄ on the grid is monotone and reaches the threshold region before failure
    for row, ft in zip(res.dbar, res.failure_time, strict=True):
        seen = row[~np.isnan(row)]
        assert np.all(np.diff(seen) >= -1e-12) and 0.9 < seen[-1] <= 0.99
        assert res.grid[~np.isnan(row)][-1] <= ft
    # larger b (Dmax = b/m) with fixed m: longer life
    assert stats.spearmanr(res.params["b"] / res.params["m"], res.failure_time).statistic > 0.5
    back = load(res.save(tmp_path / "study"))
    np.testing.assert_array_equal(back.failure_time, res.failure_time)
    np.testing.assert_array_equal(back.dbar, res.dbar)
    np.testing.assert_array_equal(back.params["m"], res.params["m"])
    assert back.meta == res.meta and list(back.status) == list(res.status)


def test_horizon_censors():
    res = run_study(paper_study("external"), 3, 0, jobs=1, horizon=10 * 3600.0)
    assert list(res.status) == ["censored"] * 3 and np.all(np.isnan(res.failure_time))


def test_bad_input():
    with pytest.raises(ValueError, match="runs"):
        run_study(paper_study("internal"), 0, 1)
    with pytest.raises(ValueError, match="model"):
        run_study(paper_study("internal"), 2, 1, model="magic")
    with pytest.raises(ValueError, match="rng"):
        run_study(paper_study("internal"), 2, -1)
    with pytest.raises(ValueError, match="J2"):
        run_study(
            Study("fixed", distributions={"J2": stats.norm(0.2, 0.01)}), 2, 1, model="reduced"
        )
    for eps in (0.0, 1.0, float("nan")):
        with pytest.raises(ValueError, match="eps"):
            run_study(paper_study("internal"), 2, 1, eps=eps)


def test_eps_reaches_the_fleet_integrator():
    from fdlab.fleet import full_lives

    st = paper_study("internal")
    p, s, _ = st.draw(run_seed(3, 0))
    res = run_study(st, 1, 3, jobs=1, eps=0.05, grid=np.zeros(0))  # coarse steps: quick
    assert res.failure_time[0] == full_lives([p], [s], eps=0.05)[0][0]
    assert res.failure_time[0] != full_lives([p], [s], eps=0.1)[0][0]


def test_dask_local_cluster():
    distributed = pytest.importorskip("distributed")
    with (
        distributed.LocalCluster(
            n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        res = run_study(paper_study("external"), 4, 9, executor=client.get_executor(), chunk_size=2)
    ref = run_study(paper_study("external"), 4, 9, jobs=1, chunk_size=2)
    np.testing.assert_array_equal(res.failure_time, ref.failure_time)


def test_cli_json_has_the_keys_and_no_progress_bar(capsys, tmp_path):
    import json

    from fdlab.cli import main

    assert (
        main(
            [
                "mc",
                "--mode",
                "external",
                "--runs",
                "6",
                "--seed",
                "1",
                "--jobs",
                "1",
                "--json",
                "--out",
                str(tmp_path),
            ]
        )
        == 0
    )
    captured = capsys.readouterr()
    data = json.loads(captured.out)
    assert captured.err == ""  # no tqdm bar in --json mode
    assert data["runs"] == 6 and data["failed_runs"] == 0 and data["wall_s"] > 0
    assert set(data["failure_time_h"]) == {"mean", "std", "p5", "p50", "p95", "runs"}
    assert 60 < data["failure_time_h"]["mean"] < 140
    back = load(data["saved"])
    np.testing.assert_allclose(np.sort(back.failure_time_h).mean(), data["failure_time_h"]["mean"])
    assert (tmp_path / "fan_external_full_s1.png").stat().st_size > 1000


@pytest.mark.parametrize(
    ("args", "word"),
    [
        (["--mode", "random"], "--mode"),
        (["--runs", "0"], "--runs"),
        (["--model", "x"], "--model"),
        (["--seed", "-2"], "--seed"),
        (["--jobs", "0"], "--jobs"),
    ],
)
def test_cli_bad_input_exits_2(args, word, capsys):
    from fdlab.cli import main

    assert main(["mc", *args, "--json"]) == 2
    err = capsys.readouterr().err.strip()
    assert word in err and "\n" not in err and "Traceback" not in err


def test_fan_figure_draws_every_run_and_the_reference():
    from fdlab.paper.montecarlo import paper_fan_study
    from fdlab.plots.montecarlo import fan_figure

    res = paper_fan_study("internal", 4, 0, progress=False, jobs=1)
    assert res.reference["failure_time"] / 3600 == pytest.approx(96.5, rel=1e-3)
    fig = fan_figure(res)
    assert len(fig.axes[0].lines) >= 4 + 1


def test_root_seed_of_any_rng_is_recorded_and_replays(tmp_path):
    st = Study("fixed", distributions={"J2": stats.norm(-1.0, 0.1)}, nonpositive="fail")
    root = np.random.SeedSequence(2).spawn(2)[1]  # a root with a spawn key
    res = run_study(st, 3, root, jobs=1)  # every draw fails: nothing is integrated
    assert res.meta["seed"] == 2 and res.meta["spawn_key"] == [1] and len(res.errors) == 3
    e = res.errors[2]
    assert e["spawn_key"] == [1, e["run"]]
    with pytest.raises(ValueError, match="J2"):
        st.draw(np.random.SeedSequence(e["seed"], spawn_key=tuple(e["spawn_key"])))
    # fresh entropy (128 bits) is recorded too, and the result still saves and loads
    fresh = run_study(st, 2, None, jobs=1)
    assert fresh.meta["seed"] >= 0 and load(fresh.save(tmp_path / "fresh")).meta == fresh.meta
