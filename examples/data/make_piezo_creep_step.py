#!/usr/bin/env python3
"""Writes piezo_creep_step.csv: the displacement of a piezo stage after a 50 V step at t = 1 s, for the README's
`identify piezo-creep --creep-law kelvin-voigt` example.

Synthetic, with a known answer: a Kelvin–Voigt creep chain (docs/models.md §6) x(t) = x0 + Δu·[g0 + Σ C_i·(1 −
exp(−(t − t_s)/τ_i))] for t ≥ t_s, x0 = 2 µm, Δu = 50 V, g0 = 80 nm/V, (C_i, τ_i) = (4 nm/V, 0.3 s),
(2 nm/V, 3 s), (1.5 nm/V, 30 s); 10 ms samples over 0–60 s; Gaussian displacement noise
of 2 nm from a fixed seed (Python's random module, so the file is the same on every machine). The fit should
return a settled gain g0 + ΣC_i = 87.5 nm/V and an instantaneous gain near 80 nm/V.
"""
import math
import random
from pathlib import Path

STEP_TIME_S = 1.0
STEP_V = 50.0
LEVEL_M = 2e-6
INSTANT_M_PER_V = 80e-9
CHAIN = [(4e-9, 0.3), (2e-9, 3.0), (1.5e-9, 30.0)]  # (C_i in m/V, tau_i in s)
NOISE_M = 2e-9


def main() -> None:
    rng = random.Random(20261221)
    lines = ["# synthetic piezo creep step (examples/data/make_piezo_creep_step.py)", "t_s,z_um"]
    for i in range(6001):
        t = i * 0.01
        x = LEVEL_M
        if t >= STEP_TIME_S:
            s = t - STEP_TIME_S
            x += STEP_V * (INSTANT_M_PER_V + sum(c * (1.0 - math.exp(-s / tau)) for c, tau in CHAIN))
        x += rng.gauss(0.0, NOISE_M)
        lines.append(f"{t:.2f},{x * 1e6:.6f}")
    Path(__file__).with_name("piezo_creep_step.csv").write_text("\n".join(lines) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
