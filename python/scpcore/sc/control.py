"""What a DOF's SCP is made of: each SC-experiment of the scene paired with the same experiment in a control
world (the same robot start, sequence and permutation, with less of the scene; experiment.CONTROLS).

Per trial and DOF, s = commutes in the scene and c = commutes in the control:
  environmental  c and not s   the scene made it fail (an object moved, furniture blocked the arm, ...)
  reverse        s and not c   the scene made it commute although the robot alone does not (should be rare)
  intrinsic      not c         it fails without a world: the robot's own dynamics (a drive that cannot follow)
so 1 - SCP(scene) = environmental + intrinsic - reverse. A DOF that mostly fails without a world has little room
for an environmental rate, so the rate among the trials that commute in the control (environmental given control)
is reported too. The exact McNemar test asks whether scene and control differ (two-sided binomial on the
environmental-only against the reverse-only trials).

The paper's claims are then tested twice, on the SCP (claims.paired_tests on the commute matrix) and on the
environmental part (the same tests on "no environmental failure", so "the wheels below every other DOF" reads
"the wheels fail because of the world more often than every other DOF")."""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from ..errors import InvalidArgumentError
from ..stats import bootstrap_tau, kendall_tau, sign_test, wilson_interval
from .claims import ALWAYS_COMMUTES, arm_dofs, paired_tests
from .names import name_width, short_name

TAU_RESAMPLES = 2000


def _check_pair(scene: np.ndarray, control: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    scene, control = np.asarray(scene, dtype=bool), np.asarray(control, dtype=bool)
    if scene.shape != control.shape or scene.ndim != 2:
        raise InvalidArgumentError(f"scene and control: expected two (trials, dofs) arrays of one shape, got "
                                   f"{scene.shape} and {control.shape}")
    return scene, control


def environmental(scene: np.ndarray, control: np.ndarray) -> np.ndarray:
    """(trials, dofs) booleans: commutes in the control, not in the scene."""
    scene, control = _check_pair(scene, control)
    return control & ~scene


def _rate(count: int, trials: int) -> dict[str, Any]:
    return {"count": int(count), "of": int(trials), "rate": count / trials if trials else math.nan,
            "ci95": list(wilson_interval(int(count), trials))}


def decompose(scene: np.ndarray, control: np.ndarray, dof_names: Sequence[str]) -> list[dict[str, Any]]:
    """Per DOF: SCP in the scene and the control, the environmental, reverse and intrinsic rates and the
    environmental rate among the trials that commute in the control, each with a 95 % Wilson interval (nan, with
    the interval [0, 1], when none does), and the exact McNemar test between scene and control."""
    scene, control = _check_pair(scene, control)
    if scene.shape[1] != len(dof_names):
        raise InvalidArgumentError(f"decompose: {scene.shape[1]} DOF columns for {len(dof_names)} names")
    trials = scene.shape[0]
    rows = []
    for d, name in enumerate(dof_names):
        s, c = scene[:, d], control[:, d]
        environmental_only, reverse_only = int(np.sum(c & ~s)), int(np.sum(s & ~c))
        rows.append({
            "dof": name, "trials": trials,
            "scp_scene": _rate(int(s.sum()), trials), "scp_control": _rate(int(c.sum()), trials),
            "environmental": _rate(environmental_only, trials), "reverse": _rate(reverse_only, trials),
            "environmental_given_control": _rate(environmental_only, int(c.sum())),
            "intrinsic": _rate(int(np.sum(~c)), trials),
            "mcnemar": {"environmental_only": environmental_only, "reverse_only": reverse_only,
                        "p": sign_test(environmental_only, reverse_only)},
        })
    return rows


def _tau(values: np.ndarray, contact: np.ndarray, columns: Sequence[int]) -> dict[str, Any]:
    tau, interval, defined = bootstrap_tau(values[:, columns].astype(float), contact[:, columns].astype(float),
                                           resamples=TAU_RESAMPLES, seed=0)
    clean = lambda v: None if math.isnan(v) else float(v)  # noqa: E731
    return {"tau": clean(tau), "ci95": [clean(v) for v in interval], "defined_resamples": defined,
            "dofs": len(columns)}


def environmental_vs_contact(scene: np.ndarray, control: np.ndarray, touched: np.ndarray,
                             dof_names: Sequence[str]) -> dict[str, Any]:
    """Kendall's tau-b between the per-DOF environmental rate and the per-DOF fraction of scene experiments in
    which the robot touched the scene, with a percentile bootstrap interval over trials: over all DOFs and,
    for a robot with a known arm, over the arm alone."""
    env = environmental(scene, control)
    touched = np.asarray(touched, dtype=bool)
    if touched.shape != env.shape:
        raise InvalidArgumentError(f"touched: expected shape {env.shape}, got {touched.shape}")
    names = list(dof_names)
    result = {"all": _tau(env, touched, range(len(names))), "resamples": TAU_RESAMPLES,
              "definition": "Kendall tau-b between the per-DOF environmental rate (commutes in the control, not "
                            "in the scene) and the per-DOF fraction of scene experiments with robot contact with "
                            "the scene (support excluded); percentile bootstrap over trials"}
    arm = arm_dofs(names)
    result["arm"] = _tau(env, touched, [names.index(n) for n in arm]) if arm else None
    return result


def always_commutes(scene: np.ndarray, control: np.ndarray, dof_names: Sequence[str]) -> list[dict[str, Any]]:
    """The paper's "torso lift SCP = 1", for the SCP and for the environmental part (no environmental failure)."""
    env = environmental(scene, control)
    results = []
    for name in ALWAYS_COMMUTES:
        if name not in dof_names:
            continue
        d = list(dof_names).index(name)
        trials = scene.shape[0]
        results.append({"claim": f"{name} always commutes", "dof": name,
                        "scp": _rate(int(scene[:, d].sum()), trials),
                        "environmental": _rate(int(env[:, d].sum()), trials),
                        "holds_scp": bool(scene[:, d].all()), "holds_environmental": bool(not env[:, d].any())})
    return results


def claims_against_control(scene: np.ndarray, control: np.ndarray, dof_names: Sequence[str]) -> dict[str, Any]:
    """Each ordering claim of the paper tested on the SCP and on its environmental part (paired tests on the
    same trials), and the always-commutes claim for both."""
    env = environmental(scene, control)
    return {"scp": paired_tests(scene, dof_names), "environmental": paired_tests(~env, dof_names),
            "always_commutes": always_commutes(scene, control, dof_names),
            "definition": "the ordering claims' paired tests on the scene's commute matrix (scp) and on "
                          "'no environmental failure' (environmental: a DOF 'below' another fails because of "
                          "the world more often)"}


def environmental_sweep(scene_at: Sequence[np.ndarray], control_at: Sequence[np.ndarray], reference: np.ndarray,
                        dof_names: Sequence[str], thresholds: Sequence[float]) -> dict[str, Any]:
    """Across the sweep: Kendall tau-b between each threshold's per-DOF environmental rate and reference (the
    default threshold's), and each ordering claim's environmental paired test per threshold."""
    taus, claims = [], {}
    for scene, control in zip(scene_at, control_at):
        env = environmental(scene, control)
        tau = kendall_tau(env.mean(axis=0), reference)
        taus.append(None if math.isnan(tau) else tau)
        for result in paired_tests(~env, dof_names):
            claims.setdefault(result["claim"], []).append({"holds": result["holds"],
                                                           "max_p_holm": result["max_p_holm"]})
    return {"thresholds": list(thresholds), "tau_vs_default": taus, "claims": claims}


def format_decomposition(rows: Sequence[dict[str, Any]], control_name: str) -> str:
    """The table printed under the SCP table."""
    def cell(rate: dict[str, Any]) -> str:
        low, high = rate["ci95"]
        return f"{rate['rate']:.2f} [{low:.2f},{high:.2f}]"

    w = name_width([row["dof"] for row in rows])
    lines = [f"decomposition against the {control_name} control (the same starts, sequences and permutations); "
             "environmental: commutes in the control, not in the scene; reverse: the other way; intrinsic: does "
             "not commute in the control; 95 % Wilson intervals; McNemar: exact, two-sided",
             f"{'DOF':<{w}} {'SCP scene':>17} {'SCP control':>17} {'environmental':>17} {'reverse':>17} "
             f"{'intrinsic':>17} {'McNemar p':>10}  environmental given control"]
    for row in rows:
        given = row["environmental_given_control"]
        lines.append(f"{short_name(row['dof']):<{w}} {cell(row['scp_scene']):>17} {cell(row['scp_control']):>17} "
                     f"{cell(row['environmental']):>17} {cell(row['reverse']):>17} {cell(row['intrinsic']):>17} "
                     f"{row['mcnemar']['p']:>10.2g}  {given['count']}/{given['of']}"
                     + (f" {cell(given)}" if given["of"] else ""))
    return "\n".join(lines)
