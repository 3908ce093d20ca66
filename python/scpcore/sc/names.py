"""How DOF names show in the text tables: without a trailing "_joint", in a column as wide as the longest."""

from __future__ import annotations

from typing import Sequence


def short_name(dof: str) -> str:
    return dof[:-6] if dof.endswith("_joint") else dof


def name_width(names: Sequence[str], least: int = 16) -> int:
    """The width of a table's DOF column: its longest short name, at least `least`."""
    return max([least] + [len(short_name(n)) for n in names])
