"""The chunked reduced-model fleet: same units and failure times as run_study, any chunking."""

import numpy as np
import pytest
from scipy import stats

from fdlab import inputs
from fdlab.fleet import batch, reduced
from fdlab.params import PAPER
from fdlab.reliability.montecarlo import run_study
from fdlab.reliability.sampling import Study, paper_study

NO_GRID = np.zeros(0)


@pytest.mark.parametrize("mode", ["internal", "external", "both"])
def test_same_units_and_failure_times_as_run_study(mode):
    study = paper_study(mode)
    ref = run_study(study, 300, 5, model="reduced", jobs=1, grid=NO_GRID)
    fast = batch.reduced_fleet(study, 300, 5)
    assert np.all(np.isfinite(fast.failure_time))
    np.testing.assert_allclose(fast.failure_time, ref.failure_time, rtol=1e-12)


def test_same_answer_for_any_chunk_size_and_job_count():
    study = paper_study("both")
    one = batch.reduced_fleet(study, 40, 11)
    for chunk_size, jobs in ((7, 1), (1, 1), (13, 2)):
        other = batch.reduced_fleet(study, 40, 11, chunk_size=chunk_size, jobs=jobs)
        assert np.array_equal(other.failure_time, one.failure_time), (chunk_size, jobs)


def test_a_unit_does_not_depend_on_the_others_in_its_batch():
    table = reduced.sharp_stage_table(PAPER, 20.0)
    b = np.array([10.0, 8.0, 12.5, 9.1])
    m = np.array([0.01, 0.012, 0.009, 0.0101])
    th, tl = inputs.FIG10.cycles(0, 64)

    def blocks(_j, units):
        return np.broadcast_to(th, (units.size, 64)), np.broadcast_to(tl, (units.size, 64))

    together = batch.cycle_lives(table, PAPER, b, m, blocks)
    for i in range(b.size):
        alone = batch.cycle_lives(table, PAPER, b[i : i + 1], m[i : i + 1], blocks)
        assert alone[0] == together[i]


def test_other_distributions_go_through_study_draw():
    study = Study(mode="internal", distributions={"b": stats.uniform(8.0, 4.0)})
    ref = run_study(study, 30, 2, model="reduced", jobs=1, grid=NO_GRID)
    fast = batch.reduced_fleet(study, 30, 2, chunk_size=8)
    np.testing.assert_allclose(fast.failure_time, ref.failure_time, rtol=1e-12)


def test_rejected_draws_follow_the_studys_policy():
    wide = {"m": stats.norm(0.01, 0.01)}  # m ≤ 0 for about one unit in six
    redraw = Study(mode="internal", distributions=wide)
    ref = run_study(redraw, 40, 4, model="reduced", jobs=1, grid=NO_GRID)
    fast = batch.reduced_fleet(redraw, 40, 4)
    np.testing.assert_allclose(fast.failure_time, ref.failure_time, rtol=1e-12)
    fail = batch.reduced_fleet(
        Study(mode="internal", distributions=wide, nonpositive="fail"), 40, 4
    )
    bad = [e["run"] for e in fail.errors]
    assert bad and all("nonpositive='fail'" in e["reason"] for e in fail.errors)
    assert np.all(np.isnan(fail.failure_time[bad]))
    good = np.setdiff1d(np.arange(40), bad)
    assert np.all(np.isfinite(fail.failure_time[good]))
    assert fail.to_dict()["errors"] == len(bad)


def test_horizon_censors():
    res = batch.reduced_fleet(paper_study("internal"), 50, 1, horizon=90 * 3600.0)
    ft = res.failure_time
    assert np.isnan(ft).any() and np.isfinite(ft).any()
    assert np.nanmax(ft) <= 90 * 3600.0
    d = res.to_dict()
    assert d["failed"] + d["censored_or_error"] == 50 and d["runs"] == 50


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"runs": 0}, "runs"),
        ({"seed": -1}, "seed"),
        ({"chunk_size": 0}, "chunk_size"),
        ({"jobs": 0}, "jobs"),
        ({"threshold": 1.5}, "threshold"),
        ({"horizon": float("inf")}, "horizon"),
    ],
)
def test_bad_arguments_name_the_field(kwargs, field):
    args = {"runs": 5, "seed": 0, **kwargs}
    with pytest.raises(ValueError, match=field):
        batch.reduced_fleet(paper_study("internal"), **args)


def test_rejects_varied_drive_parameters_and_ramps():
    with pytest.raises(ValueError, match="study: .*varies B1"):
        batch.reduced_fleet(Study(mode="fixed", distributions={"B1": stats.norm(1.0, 0.1)}), 5, 0)
    ramp = Study(mode="fixed", schedule=inputs.square(20.0, 1e4, 10.0, ramp_time=5.0))
    with pytest.raises(ValueError, match="study.schedule"):
        batch.reduced_fleet(ramp, 5, 0)
