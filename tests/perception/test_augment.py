import pytest
import torch

from perception.augment import photometric_jitter
from perception.preprocess import IMAGENET_MEAN, IMAGENET_STD


def _normalised(batch: int = 4) -> torch.Tensor:
    rgb = torch.rand(batch, 3, 8, 16, generator=torch.Generator().manual_seed(0))
    mean = torch.tensor(IMAGENET_MEAN).view(1, 3, 1, 1)
    std = torch.tensor(IMAGENET_STD).view(1, 3, 1, 1)
    return (rgb - mean) / std


def test_zero_strength_is_identity():
    images = _normalised()
    out = photometric_jitter(images, torch.Generator().manual_seed(1), strength=0.0)
    assert torch.allclose(out, images, atol=1e-5)


def test_same_seed_same_batch_and_per_sample_factors():
    images = _normalised()
    a = photometric_jitter(images, torch.Generator().manual_seed(7))
    b = photometric_jitter(images, torch.Generator().manual_seed(7))
    c = photometric_jitter(images, torch.Generator().manual_seed(8))
    assert torch.equal(a, b) and not torch.equal(a, c)
    # Each sample gets its own factors: the change in mean brightness differs across the batch.
    shift = (a - images).mean((1, 2, 3))
    assert shift.unique().numel() == len(shift)
    # Still a valid normalised image: denormalised values stay within [0, 1].
    rgb = a * torch.tensor(IMAGENET_STD).view(1, 3, 1, 1) + torch.tensor(IMAGENET_MEAN).view(1, 3, 1, 1)
    assert float(rgb.min()) >= -1e-5 and float(rgb.max()) <= 1 + 1e-5


def test_bad_strength_is_rejected():
    with pytest.raises(ValueError, match="strength"):
        photometric_jitter(_normalised(), torch.Generator(), strength=1.5)
