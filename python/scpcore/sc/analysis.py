"""What an SCP run's records say: the per-DOF estimates, the paper's orderings as paired tests, how they fare
across the threshold sweep, the SCP against contact, and the decomposition against the control. One function,
`analyse`, computes all of it from the records alone; the run writes its result and a reference replay
(sc.replay) recomputes it with the current code from the records a run committed."""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from ..stats import bootstrap_tau, kendall_tau
from .claims import paired_tests
from .control import claims_against_control, decompose, environmental, environmental_sweep, environmental_vs_contact
from .estimate import DofEstimate, estimate
from .experiment import CONTROLS, ExperimentRecord

# Bootstrap of the SCP-versus-contact rank correlation over trials.
TAU_RESAMPLES = 2000

Trials = dict[int, list[ExperimentRecord]]


def touched_matrix(trials: Trials, dof_count: int) -> np.ndarray:
    """(trials, dofs) booleans: did the robot touch the scene (support left out) in that experiment."""
    order = sorted(trials)
    touched = np.zeros((len(order), dof_count), dtype=bool)
    for row, trial in enumerate(order):
        for record in trials[trial]:
            touched[row, record.dof] = record.touched_scene
    return touched


def commute_matrix(trials: dict[int, list[ExperimentRecord]], dof_count: int, threshold: float) -> np.ndarray:
    """(trials, dofs) booleans: did the experiment of that trial and DOF commute at the threshold."""
    order = sorted(trials)
    commutes = np.zeros((len(order), dof_count), dtype=bool)
    for row, trial in enumerate(order):
        for record in trials[trial]:
            commutes[row, record.dof] = record.distance <= threshold
    return commutes


def sweep_stability(trials: dict[int, list[ExperimentRecord]], dof_names: list[str], reference: np.ndarray,
                    sweep: list[float]) -> dict[str, Any]:
    """How the DOF ranking and the paper's orderings fare across the sweep: Kendall's tau-b between each sweep
    threshold's per-DOF SCP and reference (the default threshold's), and each claim's paired test at every
    threshold."""
    taus, claims = [], {}
    for value in sweep:
        commutes = commute_matrix(trials, len(dof_names), value)
        tau = kendall_tau(commutes.mean(axis=0), reference)
        taus.append(None if math.isnan(tau) else tau)
        for result in paired_tests(commutes, dof_names):
            claims.setdefault(result["claim"], []).append({"holds": result["holds"],
                                                           "max_p_holm": result["max_p_holm"]})
    defined = [t for t in taus if t is not None]
    return {"thresholds": list(sweep), "tau_vs_default": taus, "min_tau": min(defined) if defined else None,
            "claims": claims,
            "definition": "Kendall tau-b between the per-DOF SCP at each sweep threshold and at the default one "
                          "(None where one ranking is all ties); each ordering claim's paired test per threshold"}


def scp_contact_agreement(trials: dict[int, list[ExperimentRecord]], commutes: np.ndarray) -> dict[str, Any]:
    """Kendall's tau-b between the per-DOF SCP (commutes: commute_matrix at the run's threshold) and the
    per-DOF fraction of experiments in which the robot touched nothing in the scene (the paper's "affects the
    environment", measured), with a 95 % bootstrap interval over trials."""
    untouched = ~touched_matrix(trials, commutes.shape[1])
    tau, interval, defined = bootstrap_tau(commutes.astype(float), untouched.astype(float), resamples=TAU_RESAMPLES,
                                           seed=0)
    return {"tau": None if math.isnan(tau) else tau,
            "ci95": [None if math.isnan(v) else v for v in interval],
            "resamples": TAU_RESAMPLES, "defined_resamples": defined,
            "definition": "Kendall tau-b between per-DOF SCP and per-DOF fraction of experiments without any "
                          "robot contact with the scene (support contacts excluded); percentile bootstrap over "
                          "trials"}


def control_section(finished: Trials, controls: Trials, dof_names: list[str], threshold: float, sweep: list[float],
                    control: str, fingerprint: str | None) -> dict[str, Any] | None:
    """The decomposition of each DOF's SCP against the control run of the same experiments (control.py), the
    paper's claims for the SCP and for its environmental part, and how the environmental ranking fares across the
    sweep; None without a control."""
    if CONTROLS[control] is None:
        return None
    count = len(dof_names)
    scene, alone = commute_matrix(finished, count, threshold), commute_matrix(controls, count, threshold)
    order = sorted(finished)
    records = [r for t in order for r in controls[t]]
    rows = decompose(scene, alone, dof_names)
    for row, alone_estimate in zip(rows, estimate(records, dof_names, threshold, [])):
        row["control_causes"] = alone_estimate.causes
    env = environmental(scene, alone)
    return {
        "control": control, "scene_content": CONTROLS[control], "model_fingerprint": fingerprint,
        "dofs": rows,
        "claims": claims_against_control(scene, alone, dof_names),
        "environmental_vs_contact": environmental_vs_contact(scene, alone, touched_matrix(finished, count),
                                                             dof_names),
        "sweep": environmental_sweep([commute_matrix(finished, count, t) for t in sweep],
                                     [commute_matrix(controls, count, t) for t in sweep], env.mean(axis=0),
                                     dof_names, sweep),
        "experiments": [r.to_json() for r in records],
    }


def analyse(finished: Trials, controls: Trials, dof_names: Sequence[str], threshold: float, sweep: Sequence[float],
            control: str, control_fingerprint: str | None) -> tuple[list[DofEstimate], dict[str, Any]]:
    """The estimates and the analysis sections of scp.json ("dofs", "scp_vs_contact", "paired_tests",
    "sweep_stability", "control") from a run's finished trials (scene records by trial, and the control's)."""
    names = list(dof_names)
    records = [r for t in sorted(finished) for r in finished[t]]
    estimates = estimate(records, names, threshold, sweep)
    commutes = commute_matrix(finished, len(names), threshold)
    sections = {
        "dofs": [
            {"name": e.name, "trials": e.trials, "commuting": e.commuting, "scp": e.scp,
             "ci95": list(e.interval), "state_scp": e.state_scp, "causes": e.causes, "main_cause": e.main_cause,
             "contact_fraction": e.contact_fraction, "sweep_scp": e.sweep,
             "distances": [r.distance for r in records if r.dof == d]}
            for d, e in enumerate(estimates)
        ],
        "scp_vs_contact": scp_contact_agreement(finished, commutes),
        "paired_tests": paired_tests(commutes, names),
        "sweep_stability": sweep_stability(finished, names, commutes.mean(axis=0), list(sweep)),
        "control": control_section(finished, controls, names, threshold, list(sweep), control, control_fingerprint),
    }
    return estimates, sections
