"""Warnings for results that cannot mean what they seem to: a DOF the camera never saw act, a ranking of ties."""

from __future__ import annotations

from scpcore.sc.diagnostics import VIEW_CHANGE_FRACTION, result_warnings, unseen_dofs
from scpcore.sc.estimate import estimate
from scpcore.sc.experiment import ExperimentRecord


def record(dof: int, distance: float, view_change: float | None) -> ExperimentRecord:
    return ExperimentRecord(trial=0, dof=dof, dof_name=f"j{dof}", sequence=[0.1, 0.2], permutation=[1, 0],
                            identical_images=False, moved_objects=[], base_moved=False, robot_differs=False,
                            reached_limit=False, distance=distance, view_change=view_change)


def test_a_dof_whose_actions_never_changed_the_view_is_named_and_one_that_did_is_not() -> None:
    records = [record(0, 0.0, 0.0), record(0, 0.0, VIEW_CHANGE_FRACTION), record(1, 0.0, 0.2), record(1, 0.9, 0.0)]
    assert unseen_dofs(records, ["j0", "j1"]) == ["j0"]
    warnings = result_warnings(records, estimate(records, ["j0", "j1"], 0.5, [0.5, 1.0]))
    assert len(warnings) == 1 and warnings[0].startswith("DOF 'j0': in none of its 2 experiments")


def test_records_without_a_view_change_are_not_called_unseen() -> None:
    assert unseen_dofs([record(0, 0.0, None)], ["j0"]) == []


def test_a_ranking_of_ties_is_warned_about() -> None:
    records = [record(d, 0.0, 0.5) for d in range(3)]
    warnings = result_warnings(records, estimate(records, ["j0", "j1", "j2"], 0.5, [0.5, 1.0]))
    assert warnings == ["every DOF has SCP 1.000: the ranking is all ties and tells the DOFs apart in nothing "
                        "(more trials, other start states or another camera may)"]
