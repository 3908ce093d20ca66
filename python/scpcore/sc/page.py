"""An SCP run's index.html: the SCP table, the decomposition against the control, the figures, example
SC-experiments per DOF, the warnings and the provenance (runs.page writes the HTML)."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Sequence

from ..runs import page
from ..runs.files import stored_settings
from .estimate import DofEstimate
from .examples import Example
from .names import short_name


def _scp_table(estimates: Sequence[DofEstimate]) -> str:
    return page.table(
        ["DOF", "SCP", "95 % interval", "state SCP", "contact", "n", "main cause"],
        [[e.name, f"{e.scp:.3f}", f"[{e.interval[0]:.3f}, {e.interval[1]:.3f}]", f"{e.state_scp:.3f}",
          f"{e.contact_fraction:.3f}", e.trials, e.main_cause] for e in estimates])


def _control_table(control: dict[str, Any]) -> str:
    def cell(rate: dict[str, Any]) -> str:
        return f"{rate['rate']:.2f} [{rate['ci95'][0]:.2f}, {rate['ci95'][1]:.2f}]"

    return page.table(
        ["DOF", "SCP scene", "SCP control", "environmental", "reverse", "intrinsic", "McNemar p"],
        [[row["dof"], cell(row["scp_scene"]), cell(row["scp_control"]), cell(row["environmental"]),
          cell(row["reverse"]), cell(row["intrinsic"]), f"{row['mcnemar']['p']:.2g}"] for row in control["dofs"]])


def _examples(examples: Sequence[Example], threshold: float) -> str:
    if not examples:
        return "<p>No experiment to show.</p>"
    parts = ["<p>Each strip: the start view, the view after the sequence, the view after its permutation (from the "
             f"same start). An experiment commutes when the distance of the last two is at most t = {threshold:.4g}. "
             "Replayed from the logged start state; the replay's distance is shown beside the logged one.</p>"]
    for example in examples:
        verdict = "commutes" if example.commutes else "does not commute"
        cause = "" if example.commutes else f"; main cause: {example.cause}" + (
            f" ({example.cause_bodies})" if example.cause_bodies else "")
        exact = "replay exact" if example.replayed_distance == example.distance else \
            f"replayed distance {example.replayed_distance:.4g}"
        caption = (f"{short_name(example.dof)}, trial {example.trial}: {verdict}, distance {example.distance:.4g} "
                   f"({exact}){cause}")
        parts.append(page.figure(example.image, caption))
    return "".join(parts)


def write_scp_page(directory: Path, summary: dict[str, Any], estimates: Sequence[DofEstimate], threshold: float,
                   examples: Sequence[Example]) -> Path:
    p = stored_settings(summary["parameters"])
    title = (f"SCP of {Path(p['robot']).stem} in {Path(p['scene']).stem}: {estimates[0].trials} trials x "
             f"{len(estimates)} DOFs")
    weights = summary["weights"]
    described = {"imagenet": "ImageNet weights", "file": "weights file", "random": "fixed-seed random VGG16 (no "
                 "ImageNet checkpoint found)", "none": "no network"}[weights["kind"]]
    sections = [("Result", f"<p>{summary['distance']['features']} distance ({page.escape(described)}), threshold "
                           f"t = {threshold:.4g} (calibration scale {summary['calibration']['scale']:.4g}). Drives: "
                           f"{page.escape(page.drives_label(summary))} (docs/drives.md).</p>"
                 + page.warnings(summary.get("model_warnings", []) + summary.get("warnings", []))
                 + _scp_table(estimates))]
    if summary.get("control") is not None:
        sections.append((f"Against the {summary['control']['control']} control", _control_table(summary["control"])))
    sections.append(("Figures", page.figure("scp.png", "SCP per DOF with 95 % Wilson intervals")
                     + page.figure("sweep.png", "SCP against the threshold; the dashed line is the default")))
    sections.append(("Example SC-experiments", _examples(examples, threshold)))
    sections.append(("Provenance", page.provenance(summary)))
    return page.write_page(directory, title, sections)
