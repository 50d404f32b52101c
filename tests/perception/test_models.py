"""Fast tests of perception.models: tiny inputs, both preset topologies, all four variants."""

from __future__ import annotations

import math
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
import torch
import torch.nn.functional as F
import torchvision
from torch import Tensor, nn

from data_engine.affordances import CATEGORICAL_NAMES, REGRESSION_NAMES
from perception.config import VARIANTS, BEVConfig, ModelConfig
from perception.models import GPT, AffordanceNet, build_model, grid_to_tokens, tokens_to_grid
from perception.models.geometric import (
    GeometricFusion,
    backproject_composite_pixels,
    bev_to_image_correspondences,
    image_to_bev_correspondences,
    project_ground_points,
)

SYMMETRIC = ("lateral_distance", "relative_angle")


@pytest.fixture(autouse=True)
def single_thread() -> Iterator[None]:
    """Tiny tensors gain nothing from intra-op threads, and next to other CPU jobs (parallel test runs) the
    thread pool's synchronisation made these tests 10x slower; restored afterwards."""
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)


def tiny_config(preset: str, variant: str, **overrides: object) -> ModelConfig:
    """The preset's topology (backbones, anchors, layers, heads) on small inputs."""
    if preset == "cpu":
        sizes: dict[str, object] = {"image_height": 64, "image_width": 128, "bev": BEVConfig(size=64), "n_layer": 1}
    else:
        sizes = {"image_height": 64, "image_width": 224, "bev": BEVConfig(size=64)}
    return ModelConfig.from_preset(preset, variant, **(sizes | overrides))


def inputs(cfg: ModelConfig, batch: int = 2, seed: int = 0) -> tuple[Tensor, Tensor]:
    g = torch.Generator().manual_seed(seed)
    image = torch.randn(batch, 3, cfg.image_height, cfg.image_width, generator=g)
    bev = torch.rand(batch, 3, cfg.bev.size, cfg.bev.size, generator=g)
    return image, bev


@pytest.mark.parametrize("preset", ["cpu", "paper"])
@pytest.mark.parametrize("variant", VARIANTS)
def test_forward_shapes_ranges_and_backward(preset: str, variant: str) -> None:
    torch.manual_seed(0)
    cfg = tiny_config(preset, variant)
    model = build_model(cfg).train()
    assert isinstance(model, AffordanceNet) and model.config is cfg
    assert model.num_parameters() == sum(p.numel() for p in model.parameters())
    image, bev = inputs(cfg)
    out = model(image, bev)
    assert set(out) == {"logits", "regression", "latent"}
    assert tuple(out["logits"]) == CATEGORICAL_NAMES and tuple(out["regression"]) == REGRESSION_NAMES
    assert out["latent"].shape == (2, 512)
    for logits in out["logits"].values():
        assert logits.shape == (2, 2) and torch.isfinite(logits).all()
    for name, value in out["regression"].items():
        assert value.shape == (2,)
        low = -1.0 if name in SYMMETRIC else 0.0
        assert ((value >= low) & (value <= 1.0)).all(), name
    loss = sum(F.cross_entropy(v, torch.tensor([0, 1])) for v in out["logits"].values())
    loss = loss + sum(F.mse_loss(v, torch.full_like(v, 0.3)) for v in out["regression"].values())
    loss.backward()
    for name, p in model.named_parameters():
        assert p.grad is not None, name
        assert torch.isfinite(p.grad).all(), name
    if variant == "image_only":
        assert not any("lidar" in name for name, _ in model.named_parameters())


def test_tokens_to_grid_places_token_ij_at_ij() -> None:
    batch, channels, h, w = 2, 3, 5, 22
    # Token i * w + j carries (i, j, batch index) as its features.
    ii, jj = torch.meshgrid(torch.arange(h), torch.arange(w), indexing="ij")
    per_token = torch.stack((ii.flatten(), jj.flatten()), dim=-1).float()  # (h * w, 2)
    tokens = torch.cat([torch.cat((per_token, torch.full((h * w, 1), float(b))), dim=1)[None] for b in range(batch)])
    grid = tokens_to_grid(tokens, h, w)
    assert grid.shape == (batch, channels, h, w)
    for b in range(batch):
        assert torch.equal(grid[b, 0], ii.float()) and torch.equal(grid[b, 1], jj.float())
        assert (grid[b, 2] == b).all()
    assert torch.equal(grid_to_tokens(grid), tokens)
    # The TransFuser 2022 reshape (issue #140) does not have this property.
    assert not torch.equal(tokens.reshape(batch, -1, h, w), grid)


def test_gpt_split_and_reshape_back_is_exact() -> None:
    """With the transformer layers removed the block must return each modality's grid unchanged."""
    gpt = GPT(8, 2, 2, 1, img_anchors=(2, 5), lidar_anchors=(3, 3), dropout=0.0).eval()
    gpt.blocks, gpt.ln_f = nn.Identity(), nn.Identity()
    image, lidar = torch.randn(2, 8, 2, 5), torch.randn(2, 8, 3, 3)
    out_image, out_lidar = gpt(image, lidar)
    assert torch.equal(out_image, image) and torch.equal(out_lidar, lidar)
    assert (gpt.pos_emb == 0).all() and gpt.pos_emb.shape == (1, 2 * 5 + 3 * 3, 8)


def test_gpt_init_follows_mingpt() -> None:
    gpt = GPT(64, 4, 4, 2, img_anchors=(5, 22), lidar_anchors=(8, 8), dropout=0.1)
    weights = torch.cat([m.weight.flatten() for m in gpt.modules() if isinstance(m, nn.Linear)])
    biases = torch.cat([m.bias for m in gpt.modules() if isinstance(m, nn.Linear)])
    assert abs(weights.std().item() - 0.02) < 0.002 and (biases == 0).all()


def test_latent_variant_uses_only_the_route_channel() -> None:
    cfg = tiny_config("cpu", "latent")
    model = build_model(cfg).eval()
    image, bev = inputs(cfg)
    other = bev.clone()
    other[:, :2] = torch.rand_like(other[:, :2])
    route = bev.clone()
    route[:, 2] = torch.rand_like(route[:, 2])
    with torch.no_grad():
        base, same, changed = model(image, bev)["latent"], model(image, other)["latent"], model(image, route)["latent"]
    assert torch.equal(base, same)
    assert not torch.allclose(base, changed)
    enc = model.bev_pos_encoding
    assert enc.shape == (1, 2, 64, 64)
    assert enc[0, 0, 0, 0] == -1 and enc[0, 0, -1, 0] == 1 and enc[0, 1, 0, -1] == 1
    assert (enc[0, 0, 5] == enc[0, 0, 5, 0]).all() and (enc[0, 1, :, 5] == enc[0, 1, 0, 5]).all()


def test_image_only_ignores_bev() -> None:
    cfg = tiny_config("cpu", "image_only")
    model = build_model(cfg).eval()
    image, bev = inputs(cfg)
    with torch.no_grad():
        without = model(image)
        with_bev = model(image, bev)
        with_other = model(image, torch.zeros(5, 1, 7, 7))  # not even a valid BEV: it is never read
    assert torch.equal(without["latent"], with_bev["latent"]) and torch.equal(without["latent"], with_other["latent"])


def test_fusion_variants_need_a_bev() -> None:
    cfg = tiny_config("cpu", "transfuser")
    model = build_model(cfg)
    image, bev = inputs(cfg)
    with pytest.raises(ValueError, match="needs a bev"):
        model(image)
    with pytest.raises(ValueError, match="bev must be"):
        model(image, bev[:, :2])


def test_ground_point_projection() -> None:
    u, v, valid = project_ground_points(np.array([20.0, 11.3]), np.array([0.0, 0.0]))
    assert valid.all()
    assert u[0] == pytest.approx(0.5, abs=1e-9)  # straight ahead: composite centre column
    fx = 160.0 / math.tan(math.radians(30.0))
    assert v[1] * 160 == pytest.approx(80.0 + fx * 2.3 / 10.0)  # pinhole row of a point 10 m in front of the camera
    # Left of the vehicle -> left part of the composite; beyond ~66.6 deg, behind the camera, or too close
    # (below the bottom row, ~8 m depth) -> invalid.
    u, v, valid = project_ground_points(np.array([20.0, 6.0, 0.5, 4.0, 30.0]), np.array([10.0, 15.0, 0.0, 0.0, -100.0]))
    assert valid.tolist() == [True, False, False, False, False]
    assert u[0] < 0.5
    # Back-projection is the inverse on valid points; pixels at or above the horizon have no ground point.
    x, y = np.array([10.0, 20.0, 31.0, 14.0]), np.array([0.0, 12.0, -20.0, -4.0])
    u, v, valid = project_ground_points(x, y)
    bx, by, bvalid = backproject_composite_pixels(u, v)
    assert valid.all() and bvalid.all()
    np.testing.assert_allclose(bx, x, atol=1e-9)
    np.testing.assert_allclose(by, y, atol=1e-9)
    assert not backproject_composite_pixels(np.array([0.5, 0.2]), np.array([0.5, 0.3]))[2].any()


def test_geometric_correspondence_masks() -> None:
    bev = BEVConfig()
    index, mask = bev_to_image_correspondences(bev, (8, 8), (5, 22))
    assert index.shape == mask.shape == (64, 5) and index.dtype == torch.int64 and mask.dtype == torch.bool
    grid_mask = mask.view(8, 8, 5)
    assert grid_mask[0].all()  # the far row (28-32 m) is seen by the cameras everywhere
    assert not grid_mask[7].any()  # the nearest 4 m: behind the camera or below the bottom image row
    assert not grid_mask[6, 3:5].any()  # 4-8 m straight ahead is still below the bottom row
    assert (index[~mask] == 0).all() and index.max() < 5 * 22
    # The far centre cell projects into the middle image columns.
    cols = index.view(8, 8, 5)[0, 3:5] % 22
    assert ((cols >= 9) & (cols <= 12)).all()
    index, mask = image_to_bev_correspondences(bev, (8, 8), (5, 22))
    assert index.shape == (110, 5) and index.max() < 64
    grid_mask = mask.view(5, 22, 5)
    assert not grid_mask[:3].any()  # rows above the horizon see no ground
    assert grid_mask[4].all()


def test_geometric_fusion_masks_empty_cells() -> None:
    fusion = GeometricFusion(16, BEVConfig(), img_anchors=(5, 22), lidar_anchors=(8, 8))
    image, lidar = torch.randn(2, 16, 5, 22), torch.randn(2, 16, 8, 8)
    to_image, to_lidar = fusion(image, lidar)
    assert to_image.shape == image.shape and to_lidar.shape == lidar.shape
    empty_lidar = ~fusion.lidar_any.view(8, 8)
    empty_image = ~fusion.image_any.view(5, 22)
    assert empty_lidar.any() and empty_image.any()
    assert (to_lidar[:, :, empty_lidar] == 0).all() and (to_lidar[:, :, ~empty_lidar] != 0).any()
    assert (to_image[:, :, empty_image] == 0).all()
    # A BEV cell's update depends only on image tokens its samples project to.
    cell = int(torch.nonzero(~empty_lidar.flatten())[0])
    used = set(fusion.lidar_index[cell][fusion.lidar_mask[cell]].tolist())
    unused = next(t for t in range(5 * 22) if t not in used)
    poked = image.clone()
    poked[:, :, unused // 22, unused % 22] += 10.0
    assert torch.equal(fusion(poked, lidar)[1].flatten(2)[:, :, cell], to_lidar.flatten(2)[:, :, cell])


def test_same_seed_same_initial_outputs() -> None:
    cfg = tiny_config("cpu", "transfuser")
    image, bev = inputs(cfg)
    outs = []
    for _ in range(2):
        torch.manual_seed(123)
        model = build_model(cfg).eval()
        with torch.no_grad():
            outs.append(model(image, bev))
    assert torch.equal(outs[0]["latent"], outs[1]["latent"])
    for name in REGRESSION_NAMES:
        assert torch.equal(outs[0]["regression"][name], outs[1]["regression"][name])
    torch.manual_seed(124)
    with torch.no_grad():
        assert not torch.equal(build_model(cfg).eval()(image, bev)["latent"], outs[0]["latent"])


def test_local_pretrained_weights(tmp_path: Path) -> None:
    reference = torchvision.models.resnet18(weights=None)
    path = tmp_path / "resnet18.pt"
    torch.save(reference.state_dict(), path)
    cfg = tiny_config("cpu", "image_only", pretrained_weights=str(path))
    loaded = build_model(cfg).backbone.image.net
    assert torch.equal(loaded.layer3[0].conv1.weight, reference.layer3[0].conv1.weight)
    assert torch.equal(loaded.bn1.running_var, reference.bn1.running_var)
    fresh = build_model(cfg, load_pretrained=False).backbone.image.net
    assert not torch.equal(fresh.layer3[0].conv1.weight, reference.layer3[0].conv1.weight)
    # Both branches from one file.
    torch.save({"image": reference.state_dict(), "lidar": reference.state_dict()}, path)
    model = build_model(tiny_config("cpu", "transfuser", pretrained_weights=str(path)))
    assert torch.equal(model.backbone.lidar.net.conv1.weight, reference.conv1.weight)
