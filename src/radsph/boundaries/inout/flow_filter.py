"""Filter of the cumulated crossing mass, the ``/TH/SPH_FLOW`` variable FLOW
(radioss_sph_inout.md 3.10).

A 4-pole Butterworth low-pass made of two cascaded biquads, each obtained by the bilinear
transform with pre-warping, evaluated with the current step ``T = DT2``:
``F = min(Fcut, 0.4 / T)``, ``D = tan(pi F T)``, and for section k with
``s_1 = sin(pi/8)``, ``s_2 = sin(3 pi/8)``: ``G = 1/(1 + D^2 + 2 D s_k)``,
``b0 = D^2 G``, ``b1 = 2 b0``, ``b2 = b0``, ``a1 = 2 G - 2 b0``, ``a2 = (2 D s_k - 1 - D^2) G``;
``y_n = b0 x_n + b1 x_{n-1} + b2 x_{n-2} + a1 y_{n-1} + a2 y_{n-2}``.
Section 1 filters the raw mass, section 2 filters section 1.  The history starts at 0.
``Fcut = 0`` gives the raw value.  ``Fcut`` is in 1/time of the work units.
"""

from __future__ import annotations

import math

_S = (math.sin(math.pi / 8.0), math.sin(3.0 * math.pi / 8.0))


class ButterworthFilter:
    """Running 4-pole Butterworth low-pass (see module doc); ``step`` returns the output."""

    def __init__(self, fcut: float):
        self.fcut = float(fcut)
        self.x_hist = [0.0, 0.0]    # raw input x_{n-1}, x_{n-2}
        self.y1_hist = [0.0, 0.0]   # section-1 output
        self.y2_hist = [0.0, 0.0]   # section-2 output (the filtered value)

    @property
    def value(self) -> float:
        return self.y2_hist[0]

    @staticmethod
    def coefficients(fcut: float, dt: float, k: int) -> tuple[float, float, float, float, float]:
        f = min(fcut, 0.4 / dt)
        d = math.tan(math.pi * f * dt)
        g = 1.0 / (1.0 + d * d + 2.0 * d * _S[k])
        b0 = d * d * g
        return b0, 2.0 * b0, b0, 2.0 * g - 2.0 * b0, (2.0 * d * _S[k] - 1.0 - d * d) * g

    def step(self, x: float, dt: float) -> float:
        if self.fcut <= 0.0:
            return float(x)
        if dt <= 0.0:
            return self.value
        b0, b1, b2, a1, a2 = self.coefficients(self.fcut, dt, 0)
        y1 = (b0 * x + b1 * self.x_hist[0] + b2 * self.x_hist[1]
              + a1 * self.y1_hist[0] + a2 * self.y1_hist[1])
        b0, b1, b2, a1, a2 = self.coefficients(self.fcut, dt, 1)
        y2 = (b0 * y1 + b1 * self.y1_hist[0] + b2 * self.y1_hist[1]
              + a1 * self.y2_hist[0] + a2 * self.y2_hist[1])
        self.x_hist = [float(x), self.x_hist[0]]
        self.y1_hist = [y1, self.y1_hist[0]]
        self.y2_hist = [y2, self.y2_hist[0]]
        return y2
