"""Image distances for SC-experiments, by name: the registry the run parameters and the command line read, so a
new distance is one module plus one entry here."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Callable, Protocol

import numpy as np

from ..errors import InvalidArgumentError
from .pixel import PixelDistance
from .vgg16 import Vgg16Distance

__all__ = ["DISTANCES", "ImageDistance", "PixelDistance", "Vgg16Distance", "check_distance", "make_distance"]


class ImageDistance(Protocol):
    """What a run asks of a distance (docs/extending.md)."""

    def describe(self) -> dict[str, Any]:
        """For the run's outputs and its pinned setup: "features" (the registry name), "weights" ({"kind": ...}:
        "none" for no network, else with "sha256" or "seed"), and where they apply "precision" and "device"."""
        ...

    def distances(self, first: np.ndarray, second: np.ndarray) -> np.ndarray:
        """One distance >= 0 per pair of uint8 (N, H, W, 3) images (check_pairs), 0 for identical images."""
        ...


# name -> builder(weights, device, precision, layer); the pixel distance has no network and ignores them.
DISTANCES: dict[str, Callable[..., ImageDistance]] = {
    "vgg16": lambda weights, device, precision, layer: Vgg16Distance(weights, layer=layer, device=device,
                                                                     precision=precision),
    "pixel": lambda weights, device, precision, layer: PixelDistance(),
}


def check_distance(kind: str) -> None:
    """InvalidArgumentError unless kind names a distance of DISTANCES."""
    if kind not in DISTANCES:
        raise InvalidArgumentError(f"features (--features): expected one of {', '.join(DISTANCES)}, got '{kind}'")


def make_distance(kind: str, *, weights: str | Path | None = None, device: str = "auto",
                  precision: str = "auto", layer: str = "pool5") -> ImageDistance:
    """The image distance called kind (a DISTANCES name) with its weights (None: the distance's default), device,
    precision and layer."""
    check_distance(kind)
    return DISTANCES[kind](weights, device, precision, layer)
