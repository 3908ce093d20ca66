"""The paper's claims as the tests check them, once for both paths: on a committed reference run's records
(tests/sc/test_reference_claims.py, tests/objects/test_reference_discovery.py) and on a full rerun of its study
(the tests marked study). Each takes what scpcore.sc.replay.recompute (or a discovery's summary) returns."""

from __future__ import annotations

from scpcore.sc.claims import exact_one_sided
from scpcore.stats import kendall_tau


def not_reversed(group_claim: dict) -> bool:
    """No significant evidence (one-sided exact test at the claim's alpha) of the opposite ordering."""
    pair = group_claim["pairs"][0]
    return exact_one_sided(pair["trials_lower_only"], pair["trials_higher_only"]) >= group_claim["alpha"]


def check_fetch_hierarchy(result) -> None:
    """Torso lift always commutes; the wheels below every other DOF (exact McNemar on the shared start states,
    Holm-adjusted); the shoulder group never significantly above the hand group."""
    assert result.trials == 40
    assert result.scp["torso_lift_joint"] >= 0.95, result.scp
    wheels = result.claim("wheels below every other DOF")
    assert wheels["holds"], wheels
    assert not_reversed(result.claim("shoulder group below hand group"))


def check_jackrabbot_conclusions(result) -> None:
    """The same orderings on the seven DOFs the paper's simulator drove."""
    assert result.trials == 40 and len(result.dof_names) == 7
    wheels = result.claim("wheels below every other DOF")
    assert wheels["holds"], wheels
    assert not_reversed(result.claim("shoulder group below hand group"))


def check_ranks_alike(apartment, office) -> None:
    """Fetch ranks its DOFs alike in two layouts: Kendall's tau-b of the per-DOF SCPs at least 0.6."""
    assert apartment.trials == office.trials == 30 and apartment.dof_names == office.dof_names
    tau = kendall_tau([e.scp for e in apartment.estimates], [e.scp for e in office.estimates])
    assert tau >= 0.6, (tau, apartment.scp, office.scp)


def check_wheels_fail_without_a_world(result) -> None:
    """In the empty room the wheels still fail in at least half of 20 trials, by their drives alone; the torso
    never does."""
    control = result.analysis["control"]
    assert control["control"] == "empty"
    rows = {row["dof"]: row for row in control["dofs"]}
    for wheel in ("r_wheel_joint", "l_wheel_joint"):
        assert rows[wheel]["intrinsic"]["count"] >= 10, rows[wheel]
        assert set(rows[wheel]["control_causes"]) <= {"effort saturation", "base moved"}, rows[wheel]
    assert rows["torso_lift_joint"]["intrinsic"]["count"] == 0


def check_discovery_tells_movable_from_immovable(found) -> None:
    """SC on the touched objects: movable F1 at least 0.55, immovable precision at least 0.85 with at least 8
    called; the scene offers at least 10 touched objects of each kind."""
    assert len(found.trials) == 120
    touched = found.scores["sc"]["touched"]
    assert touched["movable"]["f1"] >= 0.55
    assert touched["immovable"]["precision"] >= 0.85 and touched["immovable"]["predicted"] >= 8
    records = [o for o in found.objects() if o["touched"]]
    assert sum(o["truth"] in ("movable", "movable, not moved") for o in records) >= 10
    assert sum(o["truth"] == "immovable" for o in records) >= 10
