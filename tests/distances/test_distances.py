"""Distances: VGG16 weights loading (torchvision layout), the fallback network, the exact shortcut, bf16 vs
fp32, and the pixel distance."""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import pytest
import scpcore
import torch
from scpcore.distances import PixelDistance, Vgg16Distance
from scpcore.distances import vgg16 as features
from scpcore.distances.vgg16 import build_vgg16_features, layer_indices, load_vgg16_state_dict


def torchvision_style_state_dict(seed: int) -> dict[str, torch.Tensor]:
    """A full torchvision VGG16 checkpoint layout: features.N.* plus classifier.* (ignored by scpcore)."""
    generator = torch.Generator().manual_seed(seed)
    network = build_vgg16_features(30)
    state = {key: torch.randn(value.shape, generator=generator) * 0.05 for key, value in network.state_dict().items()}
    state["classifier.0.weight"] = torch.zeros(4, 4)
    state["classifier.0.bias"] = torch.zeros(4)
    return state


def images(seed: int, count: int, size: int = 32) -> np.ndarray:
    return np.random.default_rng(seed).integers(0, 256, (count, size, size, 3), dtype=np.uint8)


def test_layer_names_follow_torchvision_indices() -> None:
    names = layer_indices()
    assert names["conv1_1"] == 0 and names["pool1"] == 4 and names["conv5_3"] == 28 and names["pool5"] == 30


def test_a_state_dict_file_written_here_loads_and_gives_its_features(tmp_path: Path) -> None:
    state = torchvision_style_state_dict(3)
    path = tmp_path / "vgg16-test.pth"
    torch.save(state, path)
    distance = Vgg16Distance(path, precision="fp32", device="cpu")
    assert distance.weights_info["kind"] == "file" and distance.weights_info["path"] == str(path.resolve())
    reference = build_vgg16_features(30)
    reference.load_state_dict({k: v for k, v in state.items() if k.startswith("features.")})
    batch = images(0, 3)
    x = torch.from_numpy(batch).permute(0, 3, 1, 2).float() / 255.0
    x = (x - torch.tensor([0.485, 0.456, 0.406]).view(1, 3, 1, 1)) / torch.tensor([0.229, 0.224, 0.225]).view(1, 3, 1, 1)
    with torch.inference_mode():
        expected = reference.eval()(x).reshape(3, -1)
    torch.testing.assert_close(distance.features(batch), expected)


def test_without_weights_the_fixed_seed_fallback_is_used_and_said(monkeypatch, tmp_path: Path) -> None:
    monkeypatch.setattr(torch.hub, "get_dir", lambda: str(tmp_path))  # an empty hub cache
    first, second = Vgg16Distance(precision="fp32"), Vgg16Distance(precision="fp32")
    assert first.weights_info["kind"] == "random" and "vgg16-397923af.pth" in first.weights_info["note"]
    batch = images(1, 2)
    torch.testing.assert_close(first.features(batch), second.features(batch))  # same seed, same network
    conv = first.network.features[0]
    assert float(conv.bias.abs().max()) == 0.0  # torchvision's init: zero bias
    fan_out = conv.out_channels * 9
    assert float(conv.weight.std()) == pytest.approx((2.0 / fan_out) ** 0.5, rel=0.1)  # kaiming normal, fan_out


def test_the_hub_cache_checkpoint_is_found_by_name_but_labelled_by_its_hash(monkeypatch, tmp_path: Path) -> None:
    (tmp_path / "checkpoints").mkdir()
    cached = tmp_path / "checkpoints" / "vgg16-397923af.pth"
    torch.save(torchvision_style_state_dict(4), cached)
    monkeypatch.setattr(torch.hub, "get_dir", lambda: str(tmp_path))
    found = Vgg16Distance(precision="fp32").weights_info
    assert found["path"] == str(cached.resolve())
    assert found["kind"] == "file"  # the ImageNet file name, other contents: before 0.5 this said "imagenet"


def test_imagenet_weights_are_recognised_by_their_published_hash_whatever_the_name(monkeypatch,
                                                                                    tmp_path: Path) -> None:
    path = tmp_path / "renamed.pth"
    torch.save(torchvision_style_state_dict(5), path)
    digest = hashlib.sha256(path.read_bytes()).hexdigest()
    monkeypatch.setattr(features, "IMAGENET_SHA256_PREFIX", digest[:8])  # as if this file were the published one
    assert Vgg16Distance(path, precision="fp32").weights_info["kind"] == "imagenet"


def test_auto_precision_is_fp32_on_every_machine() -> None:
    assert Vgg16Distance(precision="auto", device="cpu").precision == "fp32"


def test_missing_corrupt_and_wrong_weights_files_raise_errors_naming_the_path(tmp_path: Path) -> None:
    missing = tmp_path / "absent.pth"
    with pytest.raises(scpcore.WeightsError, match="absent.pth"):
        Vgg16Distance(missing)
    corrupt = tmp_path / "corrupt.pth"
    corrupt.write_bytes(b"this is not a checkpoint")
    with pytest.raises(scpcore.WeightsError, match="corrupt.pth"):
        load_vgg16_state_dict(corrupt)
    incomplete = tmp_path / "incomplete.pth"
    state = torchvision_style_state_dict(5)
    del state["features.28.weight"]
    torch.save(state, incomplete)
    with pytest.raises(scpcore.WeightsError, match=r"incomplete.pth.*features.28.weight"):
        load_vgg16_state_dict(incomplete)
    reshaped = tmp_path / "reshaped.pth"
    state = torchvision_style_state_dict(6)
    state["features.0.weight"] = torch.zeros(64, 1, 3, 3)
    torch.save(state, reshaped)
    with pytest.raises(scpcore.WeightsError, match=r"reshaped.pth.*features.0.weight"):
        load_vgg16_state_dict(reshaped)


def test_byte_identical_images_have_zero_distance_without_running_the_network() -> None:
    distance = Vgg16Distance(precision="fp32")

    def refuse(*args, **kwargs):
        raise AssertionError("the network ran on identical images")

    distance.network.forward = refuse
    batch = images(2, 4)
    assert np.array_equal(distance.distances(batch, batch.copy()), np.zeros(4))


def test_vgg_distance_is_the_squared_feature_difference() -> None:
    distance = Vgg16Distance(precision="fp32")
    a, b = images(3, 2), images(4, 2)
    features = distance.features(np.concatenate([a, b]))
    expected = ((features[:2] - features[2:]) ** 2).sum(dim=1).numpy()
    np.testing.assert_allclose(distance.distances(a, b), expected, rtol=1e-6)
    assert np.all(distance.distances(a, b) > 0)


def test_pixel_distance_is_the_mean_squared_difference() -> None:
    a = np.zeros((1, 2, 2, 3), np.uint8)
    b = a.copy()
    b[0, 0, 0, 0] = 255
    assert PixelDistance().distances(a, b)[0] == pytest.approx(1.0 / 12.0)
    assert PixelDistance().distances(a, a)[0] == 0.0


@pytest.mark.slow
def test_bf16_distances_stay_within_a_few_percent_of_fp32_on_rendered_pairs(apartment: scpcore.Model) -> None:
    from scpcore.sc.experiment import ExperimentRunner

    runner = ExperimentRunner(apartment)
    firsts, seconds = [], []
    for trial, dof in ((0, 0), (1, 3), (2, 4), (3, 6)):
        start = runner.start(5, trial)
        _, a, b = runner.run(start, 5, trial, dof)
        firsts.append(a)
        seconds.append(b)
    a, b = np.stack(firsts), np.stack(seconds)
    reference = Vgg16Distance(precision="fp32").distances(a, b)
    reduced = Vgg16Distance(precision="bf16").distances(a, b)
    assert np.all(reference > 0)
    # bf16 rounds features, so its error has a floor: relative for clearly different views, absolute for
    # near-identical ones (an arm that ends where it should leaves distances of a few hundredths).
    far = reference >= 0.1
    assert far.any() and (~far).any()
    np.testing.assert_allclose(reduced[far], reference[far], rtol=0.05)
    np.testing.assert_allclose(reduced[~far], reference[~far], atol=0.01)


def test_a_distance_registered_by_name_is_offered_by_the_command_line_and_used_by_a_run(
        monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    """A new distance is one class plus one DISTANCES entry: the command line lists it, the run parameters accept
    it and the run's outputs say it was used."""
    from dataclasses import dataclass

    from scpcore import distances
    from scpcore.cli import build_parser
    from scpcore.sc.run import RunParameters, ScpRun

    @dataclass
    class MeanDistance:
        def describe(self) -> dict:
            return {"features": "mean", "definition": "squared difference of the mean brightness",
                    "weights": {"kind": "none"}}

        def distances(self, first: np.ndarray, second: np.ndarray) -> np.ndarray:
            a, b = distances.pairs.check_pairs(first, second)
            return (a.reshape(len(a), -1).mean(axis=1) / 255.0 - b.reshape(len(b), -1).mean(axis=1) / 255.0) ** 2

    monkeypatch.setitem(distances.DISTANCES, "mean", lambda weights, device, precision, layer: MeanDistance())
    assert build_parser().parse_args(["run", "--features", "mean"]).features == "mean"
    result = ScpRun(tmp_path / "run", RunParameters.of(trials=2, length=2, features="mean", control="none",
                                                       threads=1, dofs=["torso_lift_joint"])).run()
    assert result.summary["distance"]["features"] == "mean"
    assert result.summary["resolved"]["features"] == "mean"
    with pytest.raises(scpcore.InvalidArgumentError, match=r"features \(--features\): expected one of .*mean"):
        RunParameters.of(features="means").validate()
