"""The network-free distance: mean squared RGB difference."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .pairs import check_pairs


@dataclass
class PixelDistance:
    """d = mean over pixels and channels of (s1 - s2)^2, with values scaled to [0, 1]."""

    name: str = "pixel"
    weights: dict[str, Any] = field(default_factory=lambda: {"kind": "none"})

    def describe(self) -> dict[str, Any]:
        """ImageDistance.describe: the pixel distance, its definition and "weights" {"kind": "none"}."""
        return {"features": "pixel", "definition": "mean squared RGB difference, values in [0, 1]",
                "weights": self.weights}

    def distances(self, first: np.ndarray, second: np.ndarray) -> np.ndarray:
        """ImageDistance.distances: the mean squared RGB difference of each pair, in [0, 1]."""
        a, b = check_pairs(first, second)
        diff = a.astype(np.float64) / 255.0 - b.astype(np.float64) / 255.0
        return (diff * diff).reshape(len(a), -1).mean(axis=1)
