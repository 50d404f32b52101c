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
from perception.metrics import DISTANCE_NAMES

NUM_CLASSES = 2


def _mlp(in_features: int, hidden: int, out_features: int) -> nn.Sequential:
    return nn.Sequential(nn.Linear(in_features, hidden), nn.ReLU(inplace=True), nn.Linear(hidden, out_features))


class AffordanceHeads(nn.Module):
    """``z`` (B, latent) -> ``{"logits": {name: (B, 2)}, "regression": {name: (B,)}}`` in spec order."""

    def __init__(self, latent_dim: int, hidden: int, extra_features: dict[str, int] | None = None,
                 presence: tuple[str, ...] = ()) -> None:
        """``extra_features``: per categorical head, the size of features it takes beside ``z`` (see forward).
        ``presence``: distance heads that get a 2-logit "object within D" head (``ModelConfig.distance_presence``):
        their ``regression`` output is the distance head's where presence >= 0.5 and 1 (= D) elsewhere; the
        output then also holds ``presence`` (the logits) and ``regression_raw`` (the distance heads ungated, which
        the loss trains on the frames with the object within D)."""
        super().__init__()
        not_distances = set(presence) - set(DISTANCE_NAMES)
        if not_distances:
            raise ValueError(f"presence heads for fields that are not distances: {sorted(not_distances)}")
        self.presence = nn.ModuleDict({name: _mlp(latent_dim, hidden, NUM_CLASSES) for name in presence})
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
        if not self.presence:
            return {"logits": logits, "regression": regression}
        presence = {name: head(z) for name, head in self.presence.items()}
        gated = dict(regression)
        for name, presence_logits in presence.items():
            # logit 1 > logit 0 <=> softmax probability of "within D" > 0.5
            within = presence_logits[:, 1] > presence_logits[:, 0]
            gated[name] = torch.where(within, regression[name], torch.ones_like(regression[name]))
        return {"logits": logits, "regression": gated, "regression_raw": regression, "presence": presence}
