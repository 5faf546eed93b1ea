import math

import numpy as np
import pytest

from fdlab.params import PAPER, SETTABLE_FIELDS, DriveParams, ExponentialWear, LinearWear


@pytest.mark.parametrize("name", ["B1", "B2", "J1", "J2", "r1", "r2", "Km", "c"])
@pytest.mark.parametrize("bad", [-1.0, 0.0, math.nan, math.inf])
def test_bad_drive_field_is_named(name, bad):
    with pytest.raises(ValueError, match=rf"^{name} must be finite and in \(0, inf\)"):
        DriveParams(**{name: bad})


@pytest.mark.parametrize("name", ["m", "b"])
def test_bad_wear_field_is_named(name):
    with pytest.raises(ValueError, match=name):
        LinearWear(**{name: -0.5})
    with pytest.raises(ValueError, match=name):
        PAPER.with_values(**{name: float("nan")})


def test_unknown_name_lists_valid_ones():
    with pytest.raises(ValueError) as err:
        PAPER.with_values(J3=1.0)
    for name in SETTABLE_FIELDS:
        assert name in str(err.value)


def test_wrong_wear_type_is_rejected():
    with pytest.raises(ValueError, match="WearLaw"):
        DriveParams(wear=object())  # type: ignore[arg-type]


def test_paper_values_and_dmax():
    assert PAPER.J2 == 0.2 and PAPER.Km == 0.0477465
    assert PAPER.d_max == pytest.approx(1000.0)  # eq. 21: b/m = 10/0.01
    assert PAPER.with_values(m=0.02, b=12.0).d_max == pytest.approx(600.0)


def test_linear_law_inverse_and_normalisation():
    d = np.linspace(0, PAPER.d_max, 11)
    alpha = PAPER.alpha(d)
    assert alpha[0] == pytest.approx(PAPER.alpha0) and alpha[-1] == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(PAPER.deterioration(alpha), d, atol=1e-9)  # eq. 23
    # eq. 26: D̄ = (α(0) − α)/α(0) for the linear law
    np.testing.assert_allclose(PAPER.dbar(d), (PAPER.alpha0 - alpha) / PAPER.alpha0, atol=1e-12)


def test_alpha_clipped_outside_range():
    assert PAPER.alpha(-5.0) == PAPER.alpha0
    assert PAPER.alpha(2 * PAPER.d_max) == 0.0


def test_exponential_law_is_monotone_with_right_ends_and_slope():
    law = ExponentialWear(b=10.0, d_max=800.0, k=3.0)
    d = np.linspace(0, 800.0, 401)
    a = law.alpha(d)
    assert a[0] == pytest.approx(10.0) and a[-1] == pytest.approx(0.0, abs=1e-12)
    assert np.all(np.diff(a) < 0)
    np.testing.assert_allclose(law.deterioration(a[:-1]), d[:-1], atol=1e-6)
    h = 1e-4
    fd = (law.alpha(d[1:-1] + h) - law.alpha(d[1:-1] - h)) / (2 * h)
    np.testing.assert_allclose(law.dalpha_dD(d[1:-1]), fd, rtol=1e-6)


def test_exponential_law_tends_to_linear_for_small_k():
    law = ExponentialWear(b=10.0, d_max=1000.0, k=1e-6)
    d = np.linspace(0, 1000.0, 7)
    np.testing.assert_allclose(law.alpha(d), LinearWear().alpha(d), atol=1e-4)


def test_params_are_frozen():
    with pytest.raises(AttributeError):
        PAPER.J1 = 1.0  # type: ignore[misc]
