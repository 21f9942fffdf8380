"""The paper's path and its derivatives, by hand, for tests that hand a path over as numbers."""

from __future__ import annotations

import math

import numpy as np


def paper_derivatives_ned(gamma: float) -> np.ndarray:
    """``[p_d, p_d', p_d'', p_d''', p_d'''']`` of ``[20 cos(0.1 g), 10 sin(0.2 g), 0.1 g]``."""
    rows = []
    for k in range(5):
        phase = k * math.pi / 2
        rows.append(
            [
                20 * 0.1**k * math.cos(0.1 * gamma + phase),
                10 * 0.2**k * math.sin(0.2 * gamma + phase),
                0.1 * gamma if k == 0 else (0.1 if k == 1 else 0.0),
            ]
        )
    return np.array(rows)


class PaperTrajectory:
    """The paper's path as a RotorPy trajectory (z-up world): ``x(t) = F p_d(g0 + c t)``."""

    def __init__(self, gamma0: float = 0.0, cruise: float = 1.0) -> None:
        self.gamma0, self.cruise = gamma0, cruise

    def update(self, t: float) -> dict:
        d = paper_derivatives_ned(self.gamma0 + self.cruise * t)
        f = np.diag([1.0, -1.0, -1.0])
        keys = ("x", "x_dot", "x_ddot", "x_dddot", "x_ddddot")
        out = {k: f @ (d[i] * self.cruise**i) for i, k in enumerate(keys)}
        out.update(yaw=0.0, yaw_dot=0.0)
        return out


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
