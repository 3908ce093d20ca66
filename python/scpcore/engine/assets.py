"""Locating the bundled robots and scenes, by name or by path."""

from __future__ import annotations

from pathlib import Path

from ..errors import InvalidArgumentError
from .binding import ffi, lib

__all__ = ["assets_dir", "robot_path", "scene_path", "bundled_robots", "bundled_scenes", "robot_extensions"]


def assets_dir() -> Path:
    """The installed assets (inside the package) or, in a source checkout, the repository's assets/."""
    package = Path(__file__).resolve().parents[1]  # scpcore/, this file is scpcore/engine/assets.py
    for candidate in (package / "assets", package.parent.parent / "assets"):
        if (candidate / "robots").is_dir():
            return candidate
    raise InvalidArgumentError(f"scpcore assets not found beside {package} (is the package installed?)")


def robot_extensions() -> list[str]:
    """The robot file extensions the library has a loader for (scp_robot_format_extension), e.g. [".urdf"]."""
    return [ffi.string(lib.scp_robot_format_extension(i)).decode() for i in range(lib.scp_robot_format_count())]


def bundled_robots() -> list[str]:
    robots = assets_dir() / "robots"
    return sorted({path.name[:-len(extension)] for extension in robot_extensions()
                   for path in robots.glob(f"*{extension}")})


def bundled_scenes() -> list[str]:
    return sorted(p.stem for p in (assets_dir() / "scenes").glob("*.json"))


def _resolve(name_or_path: str | Path, folder: str, suffixes: list[str], known: list[str]) -> Path:
    text = str(name_or_path)
    if text.endswith(tuple(suffixes)) or "/" in text:
        path = Path(text)
        if not path.is_file():
            raise InvalidArgumentError(f"{folder[:-1]} file '{path}' does not exist")
        return path.resolve()
    for suffix in suffixes:
        path = assets_dir() / folder / f"{text}{suffix}"
        if path.is_file():
            return path
    raise InvalidArgumentError(
        f"unknown {folder[:-1]} '{text}' (bundled: {', '.join(known) or 'none'}; or give a {' or '.join(suffixes)} "
        "path)"
    )


def robot_path(name_or_path: str | Path) -> Path:
    """'fetch' -> the bundled fetch.urdf (each of robot_extensions() tried in turn); a path ending in one of them
    (or containing '/') is used as given."""
    return _resolve(name_or_path, "robots", robot_extensions(), bundled_robots())


def scene_path(name_or_path: str | Path) -> Path:
    """'apartment' -> the bundled apartment.json; a .json path is used as given."""
    return _resolve(name_or_path, "scenes", [".json"], bundled_scenes())
