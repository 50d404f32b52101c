"""The nine affordance heads, one small MLP per field of ``data_engine.affordances.AFFORDANCES``.

Separate heads (not one 12-output linear layer) so each affordance has its own hidden features and a
loss weight or a frozen head can be applied per field. Output ranges match the dataset normalisation
(``AffordanceField.normalise``): symmetric fields (lateral distance, relative angle) are
``clip(x / scale, -1, 1)`` -> ``tanh``; distances are ``min(x, D) / D`` -> ``sigmoid``. The categorical
fields return two raw logits each (cross-entropy over {0, 1}).
"""

from __future__ import annotations

import torch
from torch import Tensor, nn

from data_engine.affordances import AFFORDANCES, CATEGORICAL_NAMES, REGRESSION_NAMES

NUM_CLASSES = 2


def _mlp(in_features: int, hidden: int, out_features: int) -> nn.Sequential:
    return nn.Sequential(nn.Linear(in_features, hidden), nn.ReLU(inplace=True), nn.Linear(hidden, out_features))


class AffordanceHeads(nn.Module):
    """``z`` (B, latent) -> ``{"logits": {name: (B, 2)}, "regression": {name: (B,)}}`` in spec order."""

    def __init__(self, latent_dim: int, hidden: int, extra_features: dict[str, int] | None = None) -> None:
        """``extra_features``: per categorical head, the size of features it takes beside ``z`` (see forward)."""
        super().__init__()
        extra = dict(extra_features or {})
        unknown = set(extra) - set(CATEGORICAL_NAMES)
        if unknown:
            raise ValueError(f"extra_features for unknown categorical heads {sorted(unknown)}")
        self.extra_features = extra
        self.categorical = nn.ModuleDict({name: _mlp(latent_dim + extra.get(name, 0), hidden, NUM_CLASSES)
                                          for name in CATEGORICAL_NAMES})
        self.regression = nn.ModuleDict({name: _mlp(latent_dim, hidden, 1) for name in REGRESSION_NAMES})
        symmetric = {f.name: f.symmetric for f in AFFORDANCES}
        self.symmetric: dict[str, bool] = {name: symmetric[name] for name in REGRESSION_NAMES}

    def forward(self, z: Tensor, extras: dict[str, Tensor] | None = None) -> dict[str, dict[str, Tensor]]:
        """``extras``: the features each head of ``extra_features`` takes, concatenated to ``z``."""
        extras = extras or {}
        if set(extras) != set(self.extra_features):
            raise ValueError(f"heads expect extra features for {sorted(self.extra_features)}, got {sorted(extras)}")
        logits = {name: head(torch.cat((z, extras[name]), dim=1) if name in extras else z)
                  for name, head in self.categorical.items()}
        regression = {}
        for name, head in self.regression.items():
            raw = head(z).squeeze(-1)
            regression[name] = raw.tanh() if self.symmetric[name] else raw.sigmoid()
        return {"logits": logits, "regression": regression}
