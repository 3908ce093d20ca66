"""Exact paired tests of the orderings on shared start states: McNemar's one-sided test, the sign test for
groups, Holm's adjustment, and which claims apply to which DOF names."""

from __future__ import annotations


import numpy as np
import pytest
from scpcore.sc.claims import FETCH_CLAIMS, OrderingClaim, exact_one_sided, paired_tests


def test_a_wheel_that_never_commutes_is_shown_below_dofs_that_always_do() -> None:
    names = ["r_wheel_joint", "l_wheel_joint", "torso_lift_joint", "shoulder_pan_joint"]
    trials = 12
    commutes = np.zeros((trials, 4), dtype=bool)
    commutes[:, 2:] = True
    result = paired_tests(commutes, names, FETCH_CLAIMS)
    assert [r["claim"] for r in result] == ["wheels below every other DOF"]  # the groups' DOFs are missing
    wheels = result[0]
    assert len(wheels["pairs"]) == 4 and wheels["holds"]
    assert wheels["pairs"][0]["trials_higher_only"] == trials and wheels["pairs"][0]["p"] == pytest.approx(0.5 ** 12)


def test_equal_outcomes_show_nothing_and_a_reversed_order_is_not_shown() -> None:
    claim = OrderingClaim("a below b", ("a",), ("b",), False)
    same = np.array([[True, True], [False, False]] * 5)
    assert not paired_tests(same, ["a", "b"], [claim])[0]["holds"]
    reversed_order = np.array([[True, False]] * 10)
    result = paired_tests(reversed_order, ["a", "b"], [claim])[0]
    assert not result["holds"] and result["pairs"][0]["p"] == 1.0


def test_the_group_claim_compares_each_trials_fractions_by_the_sign_test() -> None:
    claim = OrderingClaim("low below high", ("a", "b"), ("c", "d"), True)
    rows = [[False, True, True, True]] * 9 + [[True, True, False, True]]  # 9 trials favour high, 1 favours low
    result = paired_tests(np.array(rows), ["a", "b", "c", "d"], [claim])[0]
    pair = result["pairs"][0]
    assert (pair["trials_higher_only"], pair["trials_lower_only"]) == (9, 1)
    assert pair["p"] == pytest.approx(exact_one_sided(9, 1)) and result["holds"]
