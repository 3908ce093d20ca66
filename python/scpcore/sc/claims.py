"""The paper's orderings as exact paired tests on a run's shared start states.

Every trial of a run plays one SC-experiment per DOF from the same start state, so two DOFs' outcomes are
paired by trial. "A commutes less than B" is tested one-sided with McNemar's exact test: among the trials where
exactly one of the two commutes, B is the one more often than a fair coin would make it (binomial, p = 1/2). A
group claim ("the arm joints near the shoulder commute less than those near the hand") compares each trial's
fraction of commuting DOFs in the two groups with the exact sign test, McNemar's test for groups. A claim over
several pairs ("the wheels below every other DOF") holds at level alpha when every pair's Holm-adjusted p-value
is below it.

The claims are named by DOF names, so they apply to whichever run has those DOFs (Fetch, JackRabbot).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from ..stats import holm, sign_test

ALPHA = 0.05


@dataclass(frozen=True)
class OrderingClaim:
    name: str
    lower: tuple[str, ...]                # DOFs claimed to commute less
    higher: tuple[str, ...] | None        # None: every other DOF of the run
    grouped: bool                         # True: the groups' per-trial fractions; False: every (lower, higher) pair


FETCH_CLAIMS = (
    OrderingClaim("wheels below every other DOF", ("r_wheel_joint", "l_wheel_joint"), None, False),
    OrderingClaim("shoulder group below hand group", ("shoulder_pan_joint", "shoulder_lift_joint", "upperarm_roll_joint"),
                  ("forearm_roll_joint", "wrist_flex_joint", "wrist_roll_joint"), True),
)
JACKRABBOT_CLAIMS = (
    OrderingClaim("wheels below every other DOF", ("left_wheel", "right_wheel"), None, False),
    OrderingClaim("shoulder group below hand group", ("m1n6s200_joint_1", "m1n6s200_joint_2"),
                  ("m1n6s200_joint_4", "m1n6s200_joint_5"), True),
)
CLAIMS = FETCH_CLAIMS + JACKRABBOT_CLAIMS
# "The torso lift is not associated with displacement in the environment, so it has an SCP of 1."
ALWAYS_COMMUTES = ("torso_lift_joint",)
# The arm joints of the bundled robots, for statistics over the arm alone (wheels and torso left out).
ARM_GROUPS = (
    ("shoulder_pan_joint", "shoulder_lift_joint", "upperarm_roll_joint", "elbow_flex_joint", "forearm_roll_joint",
     "wrist_flex_joint", "wrist_roll_joint"),
    ("m1n6s200_joint_1", "m1n6s200_joint_2", "m1n6s200_joint_3", "m1n6s200_joint_4", "m1n6s200_joint_5"),
)


def arm_dofs(dof_names: Sequence[str]) -> tuple[str, ...]:
    """The arm joints of a run whose DOFs include a whole known arm (Fetch's, JackRabbot's); () otherwise."""
    for group in ARM_GROUPS:
        if all(name in dof_names for name in group):
            return group
    return ()


def exact_one_sided(favouring_higher: int, favouring_lower: int) -> float:
    """P(at least favouring_higher of the discordant trials favour the higher side | no difference)."""
    return sign_test(favouring_higher, favouring_lower, "greater")


def paired_tests(commutes: np.ndarray, dof_names: Sequence[str],
                 claims: Sequence[OrderingClaim] = CLAIMS) -> list[dict[str, Any]]:
    """commutes: (trials, dofs) booleans of one run at one threshold. Returns each claim whose DOFs the run has,
    with its pairs' discordant counts and p-values and whether it holds at ALPHA."""
    names = list(dof_names)
    results = []
    for claim in claims:
        higher = claim.higher if claim.higher is not None else tuple(n for n in names if n not in claim.lower)
        if not all(n in names for n in claim.lower + higher) or not higher:
            continue
        columns = {n: commutes[:, names.index(n)].astype(float) for n in claim.lower + higher}
        if claim.grouped:
            low = np.mean([columns[n] for n in claim.lower], axis=0)
            high = np.mean([columns[n] for n in higher], axis=0)
            pairs = [("+".join(claim.lower), "+".join(higher), int(np.sum(high > low)), int(np.sum(low > high)))]
        else:
            pairs = [(a, b, int(np.sum((columns[b] > columns[a]))), int(np.sum(columns[a] > columns[b])))
                     for a in claim.lower for b in higher]
        p_values = [exact_one_sided(up, down) for _, _, up, down in pairs]
        adjusted = holm(p_values)
        results.append({
            "claim": claim.name,
            "test": "exact sign test on per-trial group fractions" if claim.grouped else "exact McNemar, one-sided",
            "trials": int(commutes.shape[0]),
            "pairs": [{"lower": a, "higher": b, "trials_higher_only": up, "trials_lower_only": down, "p": p,
                       "p_holm": q} for (a, b, up, down), p, q in zip(pairs, p_values, adjusted)],
            "max_p_holm": max(adjusted),
            "alpha": ALPHA,
            "holds": bool(max(adjusted) < ALPHA),
        })
    return results


def format_paired_tests(results: Sequence[dict[str, Any]]) -> str:
    lines = []
    for result in results:
        verdict = "holds" if result["holds"] else "not shown"
        lines.append(f"paired test, {result['claim']}: largest Holm-adjusted p = {result['max_p_holm']:.2g} over "
                     f"{len(result['pairs'])} pair(s), {result['trials']} trials ({result['test']}): {verdict} at "
                     f"{result['alpha']}")
    return "\n".join(lines)
