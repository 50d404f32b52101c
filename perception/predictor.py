"""Frozen perception model for the policy: sensor frame -> the 9 affordances in physical units."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from data_engine.affordances import AFFORDANCE_INDEX, AFFORDANCES, CATEGORICAL_NAMES, REGRESSION_NAMES
from perception.config import ModelConfig
from perception.train import load_checkpoint


class Predictor:
    def __init__(self, model: torch.nn.Module, config: ModelConfig, device: str | torch.device = "cpu") -> None:
        self.model = model.to(device).eval()
        self.config = config
        self.device = torch.device(device)

    @classmethod
    def from_checkpoint(cls, path: str | Path, device: str | torch.device = "cpu") -> Predictor:
        from perception.models import build_model

        state = load_checkpoint(Path(path))
        model = build_model(state["model_config"])
        model.load_state_dict(state["model"])
        return cls(model, state["model_config"], device)

    @torch.no_grad()
    def predict_with_probabilities(self, image: torch.Tensor, bev: torch.Tensor) -> tuple[np.ndarray, np.ndarray]:
        """Batched: (B, 9) normalised predictions (classes as 0/1, the argmax) and (B, 3) positive-class softmax
        probabilities of the categorical heads in ``CATEGORICAL_NAMES`` order."""
        out = self.model(image.to(self.device), bev.to(self.device))
        pred = np.zeros((image.shape[0], len(AFFORDANCES)), dtype=np.float32)
        prob = np.zeros((image.shape[0], len(CATEGORICAL_NAMES)), dtype=np.float32)
        for j, name in enumerate(CATEGORICAL_NAMES):
            logits = out["logits"][name].float()
            pred[:, AFFORDANCE_INDEX[name]] = logits.argmax(dim=1).cpu().numpy()
            prob[:, j] = torch.softmax(logits, dim=1)[:, 1].cpu().numpy()
        for name in REGRESSION_NAMES:
            pred[:, AFFORDANCE_INDEX[name]] = out["regression"][name].float().cpu().numpy()
        return pred, prob

    def predict_tensors(self, image: torch.Tensor, bev: torch.Tensor) -> np.ndarray:
        """Batched: normalised image (B,3,H,W) + BEV (B,3,S,S) -> (B, 9) normalised predictions (classes as 0/1)."""
        return self.predict_with_probabilities(image, bev)[0]

    def predict(self, images: list[np.ndarray], range_image: np.ndarray, elevations: np.ndarray,
                azimuths: np.ndarray, mount: tuple[float, float, float], target_point: tuple[float, float],
                composite_width: int = 704) -> dict[str, float]:
        """One frame (3 camera images HxWx3 uint8 in left/front/right order + LiDAR range image) -> physical units."""
        from perception.preprocess import bev_from_range_image, network_image, normalize_image

        image = network_image(images, composite_width, self.config)  # the same input the training cache holds
        image = normalize_image(torch.from_numpy(image))[None]
        bev = torch.from_numpy(bev_from_range_image(range_image, elevations, azimuths, mount, target_point,
                                                    self.config.bev))[None]
        pred = self.predict_tensors(image, bev)[0]
        return {field.name: float(field.denormalise(pred[k])) if field.kind == "regression" else int(pred[k])
                for k, field in enumerate(AFFORDANCES)}
