"""Warnings about an SCP run whose numbers cannot mean what they seem to: a DOF whose actions never showed in the
camera (its SCP of 1 says nothing about its effect on the world) and a ranking made of ties."""

from __future__ import annotations

from typing import Sequence

from .estimate import DofEstimate
from .experiment import ExperimentRecord

# A DOF "changed the view" in an experiment when more than this fraction of the camera's pixels (16 of 128 x 128)
# changed colour between the start view and the first branch's final view.
VIEW_CHANGE_FRACTION = 0.001


def unseen_dofs(records: Sequence[ExperimentRecord], dof_names: Sequence[str]) -> list[str]:
    """The DOFs whose actions changed the view in none of their measured experiments (records without a
    view_change, from runs before 0.11, are not counted)."""
    unseen = []
    for dof, name in enumerate(dof_names):
        changes = [r.view_change for r in records if r.dof == dof and r.view_change is not None]
        if changes and max(changes) <= VIEW_CHANGE_FRACTION:
            unseen.append(name)
    return unseen


def result_warnings(records: Sequence[ExperimentRecord], estimates: Sequence[DofEstimate]) -> list[str]:
    """One line per degenerate result of a run, empty when there is none."""
    warnings = []
    names = [e.name for e in estimates]
    for name in unseen_dofs(records, names):
        estimate = next(e for e in estimates if e.name == name)
        warnings.append(f"DOF '{name}': in none of its {estimate.trials} experiments did its actions change more "
                        f"than {VIEW_CHANGE_FRACTION:.1%} of the camera's pixels, so its SCP ({estimate.scp:.3f}) "
                        "says nothing about its effect on the world; the camera may not see it (--camera-link, "
                        "--camera-offset) or its drive may not move it")
    values = {round(e.scp, 12) for e in estimates}
    if len(estimates) > 1 and len(values) == 1:
        warnings.append(f"every DOF has SCP {estimates[0].scp:.3f}: the ranking is all ties and tells the DOFs "
                        "apart in nothing (more trials, other start states or another camera may)")
    return warnings
