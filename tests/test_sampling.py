"""Tests of fdlab.reliability.sampling: random units and random usage (Section 2.4)."""

import numpy as np
import pytest
from scipy import stats

from fdlab import inputs
from fdlab.reliability.montecarlo import run_seed
from fdlab.reliability.sampling import RandomSquare, Study, paper_study, random_square


def test_random_square_is_pure_and_lazy():
    a, b = random_square(11), random_square(11)
    # access in a different order: the same cycles
    th_late, tl_late = b.cycles(200, 205)
    th, tl = a.cycles(0, 205)
    np.testing.assert_array_equal(th[200:], th_late)
    np.testing.assert_array_equal(tl[200:], tl_late)
    assert not np.array_equal(random_square(12).cycles(0, 5)[0], th[:5])


def test_random_square_satisfies_schedule_and_is_consistent():
    s = random_square(3)
    assert isinstance(s, inputs.Schedule)
    th, tl = s.cycles(0, 3)
    bp = s.breakpoints(0.0, th[0] + tl[0] + th[1] + 1.0)
    np.testing.assert_allclose(bp[:3], [th[0], th[0] + tl[0], th[0] + tl[0] + th[1]])
    # on just inside a high phase, off inside a low phase, right-continuous at switches
    assert s.current(0.5 * th[0]) == 20.0
    assert s.current(bp[0]) == 0.0 and s.current(bp[1]) == 20.0
    assert s.piece(bp[0], bp[1]) == (0.0, 0.0)


def test_random_square_durations_are_exponential():
    th, tl = random_square(5).cycles(0, 4000)
    assert abs(th.mean() / 10000.0 - 1) < 0.05 and abs(tl.mean() / 10.0 - 1) < 0.05
    assert stats.kstest(th, stats.expon(scale=10000.0).cdf).pvalue > 0.01
    assert stats.kstest(tl, stats.expon(scale=10.0).cdf).pvalue > 0.01


def test_random_square_pickles_without_cache():
    import pickle

    s = random_square(1)
    s.cycles(0, 300)
    t = pickle.loads(pickle.dumps(s))
    np.testing.assert_array_equal(t.cycles(0, 300)[0], s.cycles(0, 300)[0])


def test_internal_draws_match_the_paper():
    st = paper_study("internal")
    vals = np.array([list(st.draw(run_seed(0, i))[2].values()) for i in range(2000)])
    m, b = vals[:, 0], vals[:, 1]  # SETTABLE_FIELDS order: m before b
    assert abs(m.mean() - 0.01) < 1e-4 and abs(m.std() - 0.001) < 1e-4
    assert abs(b.mean() - 10) < 0.1 and abs(b.std() - 1) < 0.1


def test_draw_is_a_pure_function_of_the_seed():
    st = paper_study("both")
    ss = run_seed(4, 2)
    p1, s1, v1 = st.draw(ss)
    ss.spawn(3)  # spawning elsewhere must not change the unit
    p2, s2, v2 = st.draw(ss)
    assert v1 == v2 and p1 == p2
    np.testing.assert_array_equal(s1.cycles(0, 10)[0], s2.cycles(0, 10)[0])


def test_nonpositive_policies():
    wide = {"J2": stats.norm(0.2, 0.5)}
    vals = [Study("fixed", distributions=wide).draw(run_seed(1, i))[2]["J2"] for i in range(200)]
    assert min(vals) > 0  # redraw truncates to (0, inf)
    st = Study("fixed", distributions=wide, nonpositive="fail")
    errors = 0
    for i in range(200):
        try:
            st.draw(run_seed(1, i))
        except ValueError as exc:
            assert "J2" in str(exc)
            errors += 1
    assert 0 < errors < 200


def test_bad_input():
    with pytest.raises(ValueError, match="mode"):
        Study("sometimes")
    with pytest.raises(ValueError, match="unknown parameter"):
        Study("fixed", distributions={"q": stats.norm()})
    with pytest.raises(ValueError, match="scipy.stats"):
        Study("fixed", distributions={"m": 0.01})
    with pytest.raises(ValueError, match="mean_high"):
        RandomSquare(mean_high=-1.0)
    with pytest.raises(ValueError, match="rng"):
        random_square(-3)


def test_one_rng_argument_int_seedsequence_or_generator():
    # an int and its SeedSequence are the same seed; run i is child i of the root
    np.testing.assert_array_equal(
        random_square(7).cycles(0, 50)[0],
        random_square(np.random.SeedSequence(7)).cycles(0, 50)[0],
    )
    child = np.random.SeedSequence(4).spawn(3)[2]
    assert run_seed(4, 2).spawn_key == child.spawn_key == (2,)
    st = paper_study("both")
    p1, s1, v1 = st.draw(run_seed(4, 2))
    p2, s2, v2 = st.draw(child)
    assert v1 == v2 and p1 == p2
    np.testing.assert_array_equal(s1.cycles(0, 20)[0], s2.cycles(0, 20)[0])
    # a generator is a stream: each use a fresh child, reproducible from the generator's seed
    a, b = np.random.default_rng(9), np.random.default_rng(9)
    first, second = random_square(a), random_square(a)
    assert not np.array_equal(first.cycles(0, 5)[0], second.cycles(0, 5)[0])
    np.testing.assert_array_equal(random_square(b).cycles(0, 5)[0], first.cycles(0, 5)[0])
    for bad in (True, -1, 1.5, "7"):
        with pytest.raises(ValueError, match="rng"):
            random_square(bad)


def test_given_cycles_share_the_index_check_and_the_rows():
    for src in (inputs.FIG10, random_square(2)):
        th, tl = src.cycles(3, 7)
        th2, tl2 = src.cycles(3, 7, rng=np.random.default_rng(0), units=3)
        assert th2.shape == tl2.shape == (3, 4)
        np.testing.assert_array_equal(th2, np.broadcast_to(th, (3, 4)))
        th2[0, 0] = -1.0  # the rows are copies, not views of a cache
        assert src.cycles(3, 4)[0][0] == th[0]
        with pytest.raises(ValueError, match="k0 <= k1"):
            src.cycles(5, 4)
