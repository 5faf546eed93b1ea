"""The independent estimates of Figs. 12-13 at the precision the README quotes."""

import pytest

from fdlab.paper.montecarlo import delta_method_estimate, renewal_estimate


@pytest.mark.slow  # five full-model lives
def test_delta_method_estimate_of_fig12():
    # README: "delta method 97.9 ± 19.0 h"
    est = delta_method_estimate()
    assert round(est["mean"], 1) == 97.9 and round(est["std"], 1) == 19.0
    assert est["fixed_h"] == pytest.approx(96.5, abs=0.05)  # the fixed run (96.5 h)


@pytest.mark.slow  # the sharp-stage table and a cycle-by-cycle walk over the life
def test_renewal_reward_estimate_of_fig13():
    # README: "renewal–reward 100.5 ± 11.3 h"
    est = renewal_estimate()
    assert round(est["mean"], 1) == 100.5 and round(est["std"], 1) == 11.3
