"""The nine affordance heads, one small MLP per field of ``data_engine.affordances.AFFORDANCES``.

Separate heads (not one 12-output linear layer) so each affordance has its own hidden features and a
loss weight or a frozen head can be applied per field. Output ranges match the dataset normalisation
(``AffordanceField.normalise``): symmetric fields (lateral distance, relative angle) are
``clip(x / scale, -1, 1)`` -> ``tanh``; distances are ``min(x, D) / D`` -> ``sigmoid``. The categorical
fields return two raw logits each (cross-entropy over {0, 1}).
"""

from __future__ import annotations

from torch import Tensor, nn

from data_engine.affordances import AFFORDANCES, CATEGORICAL_NAMES, REGRESSION_NAMES

NUM_CLASSES = 2


def _mlp(in_features: int, hidden: int, out_features: int) -> nn.Sequential:
    return nn.Sequential(nn.Linear(in_features, hidden), nn.ReLU(inplace=True), nn.Linear(hidden, out_features))


class AffordanceHeads(nn.Module):
    """``z`` (B, latent) -> ``{"logits": {name: (B, 2)}, "regression": {name: (B,)}}`` in spec order."""

    def __init__(self, latent_dim: int, hidden: int) -> None:
        super().__init__()
        self.categorical = nn.ModuleDict({name: _mlp(latent_dim, hidden, NUM_CLASSES) for name in CATEGORICAL_NAMES})
        self.regression = nn.ModuleDict({name: _mlp(latent_dim, hidden, 1) for name in REGRESSION_NAMES})
        symmetric = {f.name: f.symmetric for f in AFFORDANCES}
        self.symmetric: dict[str, bool] = {name: symmetric[name] for name in REGRESSION_NAMES}

    def forward(self, z: Tensor) -> dict[str, dict[str, Tensor]]:
        logits = {name: head(z) for name, head in self.categorical.items()}
        regression = {}
        for name, head in self.regression.items():
            raw = head(z).squeeze(-1)
            regression[name] = raw.tanh() if self.symmetric[name] else raw.sigmoid()
        return {"logits": logits, "regression": regression}
