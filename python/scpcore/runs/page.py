"""A run directory's index.html: one static page (no script from elsewhere, no server) with a run's tables,
figures and provenance, readable in any browser from the directory itself. Each kind of run assembles its
sections; this module only writes HTML. The page marks on its <body> how many of its images loaded
(data-images-loaded="N/M"), so that a headless browser can check it."""

from __future__ import annotations

import html
import json
from pathlib import Path
from typing import Any, Iterable, Sequence

STYLE = """
body { font-family: system-ui, sans-serif; margin: 1.5em auto; max-width: 72em; padding: 0 1em; color: #1d1d1f; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 1.6em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.9em; }
th, td { border: 1px solid #d0d0d0; padding: 0.25em 0.6em; text-align: right; }
th { background: #f0f0f2; } td:first-child, th:first-child { text-align: left; }
figure { display: inline-block; margin: 0.5em 1em 0.5em 0; vertical-align: top; }
figcaption { font-size: 0.85em; max-width: 40em; }
img { max-width: 100%; image-rendering: pixelated; border: 1px solid #ddd; }
.warning { background: #fff3cd; border: 1px solid #e0c36a; padding: 0.4em 0.8em; margin: 0.4em 0; }
pre { background: #f6f6f8; padding: 0.6em; overflow-x: auto; font-size: 0.85em; }
"""

# Counts the page's images once it has loaded: <body data-images-loaded="loaded/total">.
IMAGE_CHECK = """
window.addEventListener("load", function () {
  var images = document.images, loaded = 0;
  for (var i = 0; i < images.length; i++) if (images[i].complete && images[i].naturalWidth > 0) loaded++;
  document.body.setAttribute("data-images-loaded", loaded + "/" + images.length);
});
"""


def escape(value: Any) -> str:
    return html.escape(str(value), quote=True)


def table(header: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    head = "".join(f"<th>{escape(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{escape(cell)}</td>" for cell in row) + "</tr>" for row in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def figure(source: str, caption: str, width: int | None = None) -> str:
    size = f' width="{width}"' if width else ""
    return (f'<figure><img src="{escape(source)}" alt="{escape(caption)}"{size}>'
            f"<figcaption>{escape(caption)}</figcaption></figure>")


def warnings(lines: Sequence[str]) -> str:
    return "".join(f'<p class="warning">{escape(line)}</p>' for line in lines)


def preformatted(text: str) -> str:
    return f"<pre>{escape(text)}</pre>"


def provenance(summary: dict[str, Any]) -> str:
    """The parameters, model options, software, resolved setup and executor a run recorded, as JSON."""
    recorded = {key: summary[key] for key in ("parameters", "model_options", "software", "resolved", "executor",
                                              "weights", "seeds") if key in summary}
    return preformatted(json.dumps(recorded, indent=1, sort_keys=True))


def write_page(directory: Path, title: str, sections: Sequence[tuple[str, str]]) -> Path:
    """index.html in directory: the title and each (heading, HTML) section, in order."""
    body = "".join(f"<h2>{escape(heading)}</h2>{content}" for heading, content in sections)
    text = (f'<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><title>{escape(title)}</title>'
            f"<style>{STYLE}</style><script>{IMAGE_CHECK}</script></head>"
            f"<body><h1>{escape(title)}</h1>{body}</body></html>\n")
    path = directory / "index.html"
    temporary = directory / "index.html.tmp"
    temporary.write_text(text)
    temporary.replace(path)
    return path


def drives_label(summary: dict[str, Any]) -> str:
    """A run summary's drive profile and robot variant as headers and pages name them ("paper, robot variant
    igibson"); "urdf" for a summary from before the profiles."""
    drives = summary.get("drives") or {"profile": "urdf", "robot_variant": None}
    variant = f", robot variant {drives['robot_variant']}" if drives.get("robot_variant") else ""
    return f"{drives['profile']}{variant}"
