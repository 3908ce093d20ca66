"""The pre-registered flat-versus-textured comparison (README, "Flat colours or textures"): Fetch and JackRabbot
in the apartment and in the textured apartment, the same experiments, and what the textures change.

Runs (resumable, one directory each) and the analysis go to studies/textures/results/: textures.json,
textures.md, textures.png. Run from the repository root: python studies/textures/texture_comparison.py
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from scpcore import __version__
from scpcore.runs.files import software_versions
from scpcore.sc.run import RunParameters, ScpRun
from scpcore.stats import bootstrap_tau, holm, mcnemar_exact, wilson_interval

ROBOTS = ("fetch", "jackrabbot")
SCENES = ("apartment", "apartment_textured")
RESAMPLES = 4000


def run(directory: Path, robot: str, scene: str) -> dict[str, Any]:
    if (directory / "scp.json").is_file():
        return json.loads((directory / "scp.json").read_text())
    resume = (directory / "run.json").is_file()
    parameters = None if resume else RunParameters.of(robot=robot, scene=scene, trials=30, seed=0, control="empty",
                                                      drives="urdf")
    ScpRun(directory, parameters, resume=resume).run()
    return json.loads((directory / "scp.json").read_text())


def matrices(summary: dict[str, Any]) -> tuple[np.ndarray, np.ndarray, list[int]]:
    """(trials, dofs) booleans at the run's threshold: commutes in the scene, and fails only with the world
    (environmental: commutes in the control, not in the scene); and the trial numbers, in order."""
    names = [d["name"] for d in summary["dofs"]]
    threshold = summary["threshold"]
    trials = sorted({e["trial"] for e in summary["experiments"]})
    scene = np.zeros((len(trials), len(names)), bool)
    control = np.zeros_like(scene)
    for source, target in ((summary["experiments"], scene), (summary["control"]["experiments"], control)):
        for e in source:
            target[trials.index(e["trial"]), names.index(e["dof_name"])] = e["distance"] <= threshold
    return scene, control & ~scene, trials


def tau_entry(first: np.ndarray, second: np.ndarray) -> dict[str, Any]:
    tau, (low, high), defined = bootstrap_tau(first, second, resamples=RESAMPLES, seed=0)
    clean = lambda v: None if v is None or (isinstance(v, float) and math.isnan(v)) else float(v)  # noqa: E731
    return {"tau": clean(tau), "ci95": [clean(low), clean(high)], "defined_resamples": int(defined)}


def verdicts(summary: dict[str, Any]) -> dict[str, bool]:
    claims = {f"SCP: {c['claim']}": bool(c["holds"]) for c in summary["control"]["claims"]["scp"]}
    claims.update({f"environmental: {c['claim']}": bool(c["holds"]) for c in summary["control"]["claims"]["environmental"]})
    for c in summary["control"]["claims"]["always_commutes"]:
        claims[f"SCP: {c['claim']}"] = bool(c["holds_scp"])
    return claims


def compare_robot(flat: dict[str, Any], textured: dict[str, Any]) -> dict[str, Any]:
    names = [d["name"] for d in flat["dofs"]]
    assert names == [d["name"] for d in textured["dofs"]]
    flat_commutes, flat_environmental, flat_trials = matrices(flat)
    textured_commutes, textured_environmental, textured_trials = matrices(textured)
    assert flat_trials == textured_trials
    tests = [mcnemar_exact(flat_commutes[:, d], textured_commutes[:, d]) for d in range(len(names))]
    adjusted = holm([test["p"] for test in tests])
    rows = []
    for d, name in enumerate(names):
        row = {"dof": name}
        for label, commutes, environmental in (("flat", flat_commutes, flat_environmental),
                                               ("textured", textured_commutes, textured_environmental)):
            n = len(commutes)
            row[label] = {"scp": float(commutes[:, d].mean()), "ci95": list(wilson_interval(int(commutes[:, d].sum()), n)),
                          "environmental": float(environmental[:, d].mean()),
                          "environmental_ci95": list(wilson_interval(int(environmental[:, d].sum()), n))}
        only_flat, only_textured, p = (tests[d]["only_first_right"], tests[d]["only_second_right"],
                                       tests[d]["p"])
        row["mcnemar"] = {"only_flat": only_flat, "only_textured": only_textured, "p": p, "p_holm": adjusted[d],
                          "changes": adjusted[d] < 0.05}
        rows.append(row)
    flat_verdicts, textured_verdicts = verdicts(flat), verdicts(textured)
    scp_tau = tau_entry(flat_commutes.astype(float), textured_commutes.astype(float))
    environmental_tau = tau_entry(1.0 - flat_environmental, 1.0 - textured_environmental)
    same = all(flat_verdicts[c] == textured_verdicts.get(c) for c in flat_verdicts)
    low = scp_tau["ci95"][0]
    high = scp_tau["ci95"][1]
    if same and low is not None and low > 0.5:
        decision = "do not depend on the textures"
    elif not same or (high is not None and high < 0.5):
        decision = "depend on the textures"
    else:
        decision = "not shown either way"
    return {"dofs": rows, "scp_tau": scp_tau, "environmental_tau": environmental_tau,
            "claims": {c: {"flat": flat_verdicts[c], "textured": textured_verdicts.get(c)} for c in flat_verdicts},
            "same_verdicts": same, "decision": decision,
            "thresholds": {"flat": flat["threshold"], "textured": textured["threshold"]},
            "calibration_scales": {"flat": flat["calibration"]["scale"], "textured": textured["calibration"]["scale"]},
            "weights": flat["weights"]}


def markdown(results: dict[str, Any]) -> str:
    lines = [f"# Flat versus textured apartment (scpcore {__version__})", ""]
    for robot, r in results["robots"].items():
        lines += [f"## {robot}: conclusions {r['decision']}", "",
                  f"Threshold flat {r['thresholds']['flat']:.4g}, textured {r['thresholds']['textured']:.4g} "
                  f"(calibration scales {r['calibration_scales']['flat']:.4g}, "
                  f"{r['calibration_scales']['textured']:.4g}); weights: {r['weights']['kind']}.", "",
                  "| DOF | SCP flat | SCP textured | environmental flat | environmental textured | McNemar only flat / only textured, Holm p |",
                  "| --- | --- | --- | --- | --- | --- |"]
        for row in r["dofs"]:
            cell = lambda part, key: f"{row[part][key]:.2f} [{row[part][key + '_ci95' if key != 'scp' else 'ci95'][0]:.2f}, {row[part][key + '_ci95' if key != 'scp' else 'ci95'][1]:.2f}]"  # noqa: E731,E501
            m = row["mcnemar"]
            lines.append(f"| {row['dof']} | {cell('flat', 'scp')} | {cell('textured', 'scp')} | "
                         f"{cell('flat', 'environmental')} | {cell('textured', 'environmental')} | "
                         f"{m['only_flat']} / {m['only_textured']}, {m['p_holm']:.2g}{' (changes)' if m['changes'] else ''} |")
        fmt = lambda t: "undefined" if t["tau"] is None else f"{t['tau']:+.3f} [{t['ci95'][0]:+.3f}, {t['ci95'][1]:+.3f}]"  # noqa: E731,E501
        lines += ["", f"Kendall tau-b flat vs textured: SCP {fmt(r['scp_tau'])}; environmental part "
                      f"{fmt(r['environmental_tau'])} (paired bootstrap over trials, {RESAMPLES} resamples).", "",
                  "| claim | flat | textured |", "| --- | --- | --- |"]
        for claim, v in r["claims"].items():
            lines.append(f"| {claim} | {'holds' if v['flat'] else 'not shown'} | {'holds' if v['textured'] else 'not shown'} |")
        lines.append("")
    return "\n".join(lines)


def plot(results: dict[str, Any], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(1, len(results["robots"]), figsize=(6.5 * len(results["robots"]), 4.2))
    for ax, (robot, r) in zip(np.atleast_1d(axes), results["robots"].items()):
        names = [row["dof"].replace("_joint", "") for row in r["dofs"]]
        x = np.arange(len(names))
        for offset, label, colour in ((-0.2, "flat", "#8a8a8a"), (0.2, "textured", "#b5754a")):
            values = [row[label]["scp"] for row in r["dofs"]]
            errors = [[v - row[label]["ci95"][0] for v, row in zip(values, r["dofs"])],
                      [row[label]["ci95"][1] - v for v, row in zip(values, r["dofs"])]]
            ax.bar(x + offset, values, 0.4, yerr=errors, capsize=2, color=colour, label=label)
        ax.set_xticks(x, names, rotation=45, ha="right", fontsize=8)
        ax.set_ylim(0, 1.05)
        ax.set_ylabel("SCP")
        tau = r["scp_tau"]
        shown = "undefined" if tau["tau"] is None else f"{tau['tau']:+.2f} [{tau['ci95'][0]:+.2f}, {tau['ci95'][1]:+.2f}]"
        ax.set_title(f"{robot}: tau flat vs textured {shown}", fontsize=9)
        ax.legend(fontsize=8)
    figure.suptitle("SCP per DOF in the flat and the textured apartment (30 trials, 95 % Wilson intervals)", fontsize=10)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def views(path: Path, seeds: tuple[int, ...] = (1, 2, 5, 7)) -> None:
    """Fetch's camera at the same start states in the flat (top) and the textured (bottom) apartment, 256 x 256."""
    import scpcore
    from PIL import Image

    rows = []
    for scene in SCENES:
        model = scpcore.Model("fetch", scene)
        world = scpcore.World(model)
        with scpcore.Renderer(model, width=256, height=256) as renderer:
            row = []
            for seed in seeds:
                world.sample_start(seed)
                row.append(renderer.render(world))
        rows.append(np.concatenate(row, axis=1))
    Image.fromarray(np.concatenate(rows, axis=0)).save(path)


def screenshot(page: Path, path: Path) -> None:
    """A run's index.html as Debian's headless Chromium draws it (skipped without chromium)."""
    import shutil
    import subprocess

    browser = shutil.which("chromium")
    if browser is None:
        print(f"no chromium: {path} not drawn")
        return
    subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                    f"--screenshot={path.resolve()}", "--window-size=1280,3600", page.resolve().as_uri()],
                   check=True, capture_output=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default="studies/textures/results")
    out = Path(parser.parse_args().out)
    out.mkdir(parents=True, exist_ok=True)
    summaries = {(robot, scene): run(out / f"{robot}_{scene}", robot, scene) for robot in ROBOTS for scene in SCENES}
    results = {"version": __version__, "software": software_versions(),
               "protocol": "README.md, 'Flat colours or textures: the pre-registered comparison'",
               "robots": {robot: compare_robot(summaries[(robot, "apartment")], summaries[(robot, "apartment_textured")])
                          for robot in ROBOTS}}
    (out / "textures.json").write_text(json.dumps(results, indent=1))
    (out / "textures.md").write_text(markdown(results))
    plot(results, out / "textures.png")
    views(out / "views.png")
    screenshot(out / "fetch_apartment_textured" / "index.html", out / "index_fetch_apartment_textured.png")
    print(markdown(results))


if __name__ == "__main__":
    main()
