"""The VGG16 distance: torchvision's convolutional stack written in plain torch with its state-dict layout, so its
ImageNet checkpoint loads as is; without it a fixed-seed network with torchvision's init. Byte-identical images
have distance 0 without running the network."""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InvalidArgumentError, WeightsError
from .pairs import check_pairs

IMAGENET_MEAN = (0.485, 0.456, 0.406)
IMAGENET_STD = (0.229, 0.224, 0.225)
# torchvision's VGG16 ("configuration D"): numbers are 3x3 conv widths, "M" a 2x2 max-pool.
VGG16_CONFIG: list[int | str] = [64, 64, "M", 128, 128, "M", 256, 256, 256, "M", 512, 512, 512, "M", 512, 512, 512, "M"]
IMAGENET_CHECKPOINT = "vgg16-397923af.pth"
# torchvision's ImageNet VGG16 is published with the first digits of its SHA-256 in its file name, the check
# torch.hub applies; scpcore recognises the file by that hash, whatever it is called.
IMAGENET_SHA256_PREFIX = "397923af"
FALLBACK_SEED = 0


PRECISIONS = ("auto", "fp32", "bf16")  # auto: fp32 on every machine (see Vgg16Distance)
DEVICES = ("auto", "cpu", "cuda")

def layer_indices() -> dict[str, int]:
    """Layer name -> index in `features` (conv1_1, relu1_1, ..., pool5), torchvision numbering."""
    names: dict[str, int] = {}
    block, conv, index = 1, 1, 0
    for item in VGG16_CONFIG:
        if item == "M":
            names[f"pool{block}"] = index
            block, conv, index = block + 1, 1, index + 1
        else:
            names[f"conv{block}_{conv}"] = index
            names[f"relu{block}_{conv}"] = index + 1
            conv, index = conv + 1, index + 2
    return names


def default_weights_path() -> Path:
    """Where torch's hub cache keeps torchvision's ImageNet VGG16 checkpoint."""
    import torch

    return Path(torch.hub.get_dir()) / "checkpoints" / IMAGENET_CHECKPOINT


def _file_digest(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for chunk in iter(lambda: handle.read(1 << 20), b""):
            digest.update(chunk)
    return digest.hexdigest()


def load_vgg16_state_dict(path: str | Path) -> dict[str, Any]:
    """The `features.*` tensors of a torchvision-layout VGG16 state dict (a full checkpoint with `classifier.*`
    is accepted); raises WeightsError naming the path when the file is missing, unreadable or incomplete."""
    import torch

    path = Path(path)
    if not path.is_file():
        raise WeightsError(f"VGG16 weights file '{path}' does not exist")
    try:
        state = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as error:  # torch raises pickle, zip and runtime errors for damaged files
        raise WeightsError(f"cannot read VGG16 weights from '{path}': {type(error).__name__}: {error}") from None
    if isinstance(state, dict) and "state_dict" in state and isinstance(state["state_dict"], dict):
        state = state["state_dict"]
    if not isinstance(state, dict):
        raise WeightsError(f"'{path}' holds a {type(state).__name__}, not a VGG16 state dict")
    expected = _expected_shapes()
    features = {key: value for key, value in state.items() if key.startswith("features.")}
    missing = sorted(set(expected) - set(features))
    if missing:
        raise WeightsError(f"'{path}' is not a torchvision VGG16 state dict: missing {', '.join(missing[:4])}"
                           + (f" and {len(missing) - 4} more" if len(missing) > 4 else ""))
    for key, shape in expected.items():
        if tuple(features[key].shape) != shape:
            raise WeightsError(f"'{path}': {key} has shape {tuple(features[key].shape)}, expected {shape}")
    unexpected = sorted(set(features) - set(expected))
    if unexpected:
        raise WeightsError(f"'{path}': unexpected VGG16 feature keys {', '.join(unexpected[:4])}")
    return features


def _expected_shapes() -> dict[str, tuple[int, ...]]:
    shapes: dict[str, tuple[int, ...]] = {}
    channels, index = 3, 0
    for item in VGG16_CONFIG:
        if item == "M":
            index += 1
            continue
        shapes[f"features.{index}.weight"] = (int(item), channels, 3, 3)
        shapes[f"features.{index}.bias"] = (int(item),)
        channels, index = int(item), index + 2
    return shapes


def build_vgg16_features(up_to: int) -> Any:
    """torchvision's `vgg16().features` truncated after module `up_to`, as a module whose state-dict keys are
    `features.N.weight` / `features.N.bias`."""
    import torch
    from torch import nn

    layers: list[nn.Module] = []
    channels = 3
    for item in VGG16_CONFIG:
        if item == "M":
            layers.append(nn.MaxPool2d(kernel_size=2, stride=2))
        else:
            layers.append(nn.Conv2d(channels, int(item), kernel_size=3, padding=1))
            layers.append(nn.ReLU(inplace=True))
            channels = int(item)

    class Vgg16Features(nn.Module):
        def __init__(self) -> None:
            super().__init__()
            self.features = nn.Sequential(*layers)
            self.up_to = up_to

        def forward(self, x: torch.Tensor) -> torch.Tensor:
            for index, module in enumerate(self.features):
                x = module(x)
                if index == self.up_to:
                    break
            return x

    return Vgg16Features()


def _init_like_torchvision(network: Any, seed: int) -> None:
    """torchvision's VGG init for conv layers: Kaiming normal (fan_out, ReLU), zero bias; fixed seed."""
    import torch
    from torch import nn

    generator = torch.Generator().manual_seed(seed)
    for module in network.modules():
        if isinstance(module, nn.Conv2d):
            nn.init.kaiming_normal_(module.weight, mode="fan_out", nonlinearity="relu", generator=generator)
            nn.init.zeros_(module.bias)


class Vgg16Distance:
    """d = ||VGG16(s1) - VGG16(s2)||^2 at `layer` (default pool5, the end of the convolutional stack).

    weights: a torchvision-layout state-dict file; None looks in torch's hub cache for vgg16-397923af.pth and
    falls back to a fixed-seed network with torchvision's init. `weights_info` says which was used.
    precision: "fp32", "bf16" (autocast + channels_last) or "auto" (fp32, on every machine, so that results
    do not follow the CPU); on the CPU the network runs channels-last. device: "auto" (CUDA when present), "cpu" or
    "cuda".
    """

    name = "vgg16"

    def __init__(self, weights: str | Path | None = None, *, layer: str = "pool5", device: str = "auto",
                 precision: str = "auto", batch_size: int = 16) -> None:
        import torch

        indices = layer_indices()
        if layer not in indices:
            raise InvalidArgumentError(f"layer '{layer}' is not a VGG16 layer (one of {', '.join(indices)})")
        if precision not in PRECISIONS:
            raise InvalidArgumentError(f"precision: expected {', '.join(PRECISIONS)}, got '{precision}'")
        if device not in DEVICES:
            raise InvalidArgumentError(f"device: expected {', '.join(DEVICES)}, got '{device}'")
        if device == "cuda" and not torch.cuda.is_available():
            raise InvalidArgumentError("device 'cuda' requested but torch sees no CUDA device")
        if batch_size < 1:
            raise InvalidArgumentError("batch_size must be >= 1")
        self.layer = layer
        self.batch_size = batch_size
        self.device = torch.device("cuda" if device == "cuda" or (device == "auto" and torch.cuda.is_available())
                                   else "cpu")
        # auto is fp32 on every machine: bf16 distances differ from fp32 ones by about 2e-3 relative, and
        # would follow whether the CPU has native bf16 (docs/scp_run.md, "Precision"). bf16 only when asked.
        self.precision = "fp32" if precision == "auto" else precision
        if self.device.type == "cuda" and self.precision == "fp32":
            torch.backends.cudnn.allow_tf32 = False  # cuDNN's default TF32 convolutions are not fp32
        self.network = build_vgg16_features(indices[layer])
        if weights is None and default_weights_path().is_file():
            weights = default_weights_path()
        if weights is not None:
            path = Path(weights)
            self.network.load_state_dict(load_vgg16_state_dict(path), strict=True)
            digest = _file_digest(path)
            self.weights_info = {"kind": "imagenet" if digest.startswith(IMAGENET_SHA256_PREFIX) else "file",
                                 "path": str(path.resolve()), "sha256": digest}
        else:
            _init_like_torchvision(self.network, FALLBACK_SEED)
            self.weights_info = {"kind": "random", "seed": FALLBACK_SEED,
                                 "note": f"no {IMAGENET_CHECKPOINT} in {default_weights_path().parent} and no "
                                         "--vgg-weights given: fixed-seed network with torchvision's init"}
        self.network.eval().requires_grad_(False).to(self.device)
        # channels-last lets oneDNN pick faster convolutions on the CPU (measured +17 % in fp32 here, results
        # equal to 3e-6 relative); bf16 autocast needs it anyway.
        self.channels_last = self.device.type == "cpu" or self.precision == "bf16"
        if self.channels_last:
            self.network = self.network.to(memory_format=torch.channels_last)
        self._mean = torch.tensor(IMAGENET_MEAN, device=self.device).view(1, 3, 1, 1)
        self._std = torch.tensor(IMAGENET_STD, device=self.device).view(1, 3, 1, 1)

    def describe(self) -> dict[str, Any]:
        """ImageDistance.describe: the layer, device, precision, definition and the weights used."""
        return {"features": "vgg16", "layer": self.layer, "device": str(self.device), "precision": self.precision,
                "definition": "||VGG16(s1) - VGG16(s2)||^2, ImageNet-normalised input", "weights": self.weights_info}

    def features(self, images: np.ndarray) -> Any:
        """(N, D) float32 features (on CPU) of uint8 images (N, H, W, 3)."""
        import torch

        out = []
        with torch.inference_mode():
            for start in range(0, len(images), self.batch_size):
                batch = torch.from_numpy(np.ascontiguousarray(images[start:start + self.batch_size]))
                x = batch.to(self.device).permute(0, 3, 1, 2).float().div_(255.0)
                x = (x - self._mean) / self._std
                if self.channels_last:
                    x = x.contiguous(memory_format=torch.channels_last)
                if self.precision == "bf16":
                    with torch.autocast(device_type=self.device.type, dtype=torch.bfloat16):
                        y = self.network(x)
                else:
                    y = self.network(x)
                out.append(y.float().reshape(len(batch), -1).cpu())
        return torch.cat(out) if out else torch.empty(0)

    def distances(self, first: np.ndarray, second: np.ndarray) -> np.ndarray:
        """ImageDistance.distances: the squared distance of the pair's features, exactly 0 for identical
        images (no network call for them)."""
        a, b = check_pairs(first, second)
        result = np.zeros(len(a), dtype=np.float64)
        differ = [i for i in range(len(a)) if a[i].tobytes() != b[i].tobytes()]  # exact shortcut: d = 0
        if differ:
            features = self.features(np.concatenate([a[differ], b[differ]]))
            fa, fb = features[: len(differ)], features[len(differ):]
            result[differ] = ((fa - fb) ** 2).sum(dim=1).double().numpy()
        return result
