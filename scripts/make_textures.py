"""Writes the textures of the textured apartment (assets/textures/*.png) and the scene itself
(assets/scenes/apartment_textured.json, the bundled apartment with a texture on every part).

The textures are generated here from fixed seeds (numpy noise, no image from elsewhere), 256 x 256, mostly
light: the renderer multiplies a part's colour by its texture, so each element keeps its colour and gains the
structure of a material (planks, plaster, wallpaper, wood grain, fabric, brushed metal, print, glaze).
Run from the repository root: python scripts/make_textures.py
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from PIL import Image

SIZE = 256
ROOT = Path(__file__).resolve().parents[1]


def smooth_noise(rng: np.random.Generator, cells: int) -> np.ndarray:
    """Value noise on a cells x cells grid, bilinearly upsampled to SIZE x SIZE and tileable, in [0, 1]."""
    grid = rng.random((cells, cells))
    position = np.arange(SIZE) * cells / SIZE
    low = np.floor(position).astype(int)
    fraction = position - low
    fraction = fraction * fraction * (3 - 2 * fraction)
    high = (low + 1) % cells
    rows = grid[low][:, low] * (1 - fraction)[None, :] + grid[low][:, high] * fraction[None, :]
    rows_next = grid[high][:, low] * (1 - fraction)[None, :] + grid[high][:, high] * fraction[None, :]
    return rows * (1 - fraction)[:, None] + rows_next * fraction[:, None]


def fractal(rng: np.random.Generator, octaves: tuple[int, ...]) -> np.ndarray:
    total = sum(smooth_noise(rng, cells) / (i + 1) for i, cells in enumerate(octaves))
    return (total - total.min()) / (total.max() - total.min())


def grey(luminance: np.ndarray, tint: tuple[float, float, float] = (1.0, 1.0, 1.0)) -> np.ndarray:
    rgb = np.clip(luminance, 0, 1)[..., None] * np.array(tint)[None, None, :]
    return (np.clip(rgb, 0, 1) * 255).round().astype(np.uint8)


def wood_planks(rng: np.random.Generator) -> np.ndarray:
    y = np.arange(SIZE)[:, None] * np.ones((1, SIZE))
    plank = (y // 32).astype(int)
    offsets = rng.random(8) * SIZE
    x = (np.arange(SIZE)[None, :] + offsets[plank]) % SIZE
    grain = np.sin(x / SIZE * 2 * np.pi * 3 + 6 * fractal(rng, (4, 16))) * 0.5 + 0.5
    shade = 0.78 + 0.12 * rng.random(8)[plank] + 0.08 * grain
    shade[y % 32 < 2] *= 0.6  # the gaps between planks
    shade[(x % 128 < 2) & (plank % 2 == 0)] *= 0.7  # butt joints
    return grey(shade)


def plaster(rng: np.random.Generator) -> np.ndarray:
    return grey(0.82 + 0.12 * fractal(rng, (4, 8, 32, 64)))


def wallpaper(rng: np.random.Generator) -> np.ndarray:
    x = np.arange(SIZE)[None, :] * np.ones((SIZE, 1))
    y = np.arange(SIZE)[:, None] * np.ones((1, SIZE))
    stripes = 0.5 + 0.5 * np.cos(x / SIZE * 2 * np.pi * 8)
    dots = (np.hypot((x % 32) - 16, (y % 32) - 16) < 4) & ((x // 32) % 2 == (y // 32) % 2)
    return grey(0.80 + 0.12 * stripes - 0.18 * dots + 0.04 * fractal(rng, (32,)))


def wood_grain(rng: np.random.Generator) -> np.ndarray:
    warp = fractal(rng, (4, 8))
    rings = np.sin((np.arange(SIZE)[:, None] / SIZE * 2 * np.pi * 12) + 9 * warp) * 0.5 + 0.5
    return grey(0.72 + 0.22 * rings ** 3 + 0.05 * fractal(rng, (64,)))


def fabric(rng: np.random.Generator) -> np.ndarray:
    x = np.arange(SIZE)[None, :] * np.ones((SIZE, 1))
    y = np.arange(SIZE)[:, None] * np.ones((1, SIZE))
    weave = np.where(((x // 4) + (y // 4)) % 2 == 0, np.sin(x * np.pi / 4) ** 2, np.sin(y * np.pi / 4) ** 2)
    return grey(0.72 + 0.18 * weave + 0.08 * fractal(rng, (8, 32)))


def brushed_metal(rng: np.random.Generator) -> np.ndarray:
    streaks = rng.random(SIZE)[None, :].repeat(SIZE, axis=0)
    streaks = (streaks + np.roll(streaks, 1, axis=1) + np.roll(streaks, -1, axis=1)) / 3
    return grey(0.82 + 0.12 * streaks + 0.04 * fractal(rng, (4,)))


def printed(rng: np.random.Generator) -> np.ndarray:
    """A label: light ground, dark text-like lines and a few coloured blocks."""
    image = np.ones((SIZE, SIZE, 3)) * 0.92
    for _ in range(14):  # text lines
        row, start = rng.integers(8, SIZE - 8), rng.integers(0, SIZE // 2)
        length = rng.integers(SIZE // 6, SIZE // 2)
        for word in range(start, min(SIZE, start + length), 14):
            image[row:row + 4, word:word + rng.integers(6, 12)] = 0.25
    for _ in range(4):  # blocks of colour
        r, c = rng.integers(0, SIZE - 48, size=2)
        image[r:r + rng.integers(16, 48), c:c + rng.integers(16, 48)] = rng.uniform(0.3, 1.0, size=3)
    return (np.clip(image, 0, 1) * 255).round().astype(np.uint8)


def glaze(rng: np.random.Generator) -> np.ndarray:
    speckles = rng.random((SIZE, SIZE)) > 0.985
    return grey(0.86 + 0.1 * fractal(rng, (8, 16)) - 0.35 * speckles)


TEXTURES = {"wood_planks": wood_planks, "plaster": plaster, "wallpaper": wallpaper, "wood_grain": wood_grain,
            "fabric": fabric, "brushed_metal": brushed_metal, "printed": printed, "glaze": glaze}
# Metres per image, by texture.
TEXTURE_SIZES = {"wood_planks": 1.6, "plaster": 1.5, "wallpaper": 0.8, "wood_grain": 0.6, "fabric": 0.25,
                 "brushed_metal": 0.5, "printed": 0.2, "glaze": 0.15}
SOFT = {"sofa", "bed"}
METAL = {"fridge", "counter", "microwave", "radiator", "sink_tap", "desk_monitor"}


def texture_for(element: dict) -> str:
    name, category = element["name"], element["category"]
    if category == "floor":
        return "wood_planks"
    if category == "wall":
        return "wallpaper" if sum(map(ord, name)) % 2 else "plaster"
    if name in SOFT:
        return "fabric"
    if name in METAL:
        return "brushed_metal"
    if category in ("furniture", "fixture"):
        return "wood_grain"
    return "printed" if element["parts"][0]["shape"] == "box" else "glaze"


def main() -> None:
    folder = ROOT / "assets" / "textures"
    folder.mkdir(exist_ok=True)
    for index, (name, make) in enumerate(TEXTURES.items()):
        Image.fromarray(make(np.random.default_rng(2700 + index))).save(folder / f"{name}.png", optimize=True)
    scene = json.loads((ROOT / "assets" / "scenes" / "apartment.json").read_text())
    scene["name"] = "apartment (textured)"
    scene["description"] = ("The bundled apartment with a generated texture on every element (scripts/"
                            "make_textures.py): the same layout, colours, masses and categories.")
    for element in scene["elements"]:
        texture = texture_for(element)
        element["texture"] = f"../textures/{texture}.png"
        element["texture_size"] = TEXTURE_SIZES[texture]
    (ROOT / "assets" / "scenes" / "apartment_textured.json").write_text(json.dumps(scene, indent=1) + "\n")


if __name__ == "__main__":
    main()
