"""Draws a finished SCP run's figures (scp.png, sweep.png) again from its scp.json alone, as the run would have
drawn them: for a run committed without its figures.

    python scripts/redraw_scp_figures.py RUN_DIRECTORY [...]
"""

from __future__ import annotations

import sys
from pathlib import Path

from scpcore.sc.report import redraw_figures


def main(arguments: list[str]) -> int:
    if not arguments:
        print(__doc__, file=sys.stderr)
        return 2
    for directory in arguments:
        for path in redraw_figures(Path(directory)):
            print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
