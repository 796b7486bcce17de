"""The measured object pose as a real sensor delivers it (docs/model.md §8): motion capture or a camera
samples the plant's true pose every `period` s, adds white noise per axis and delivers the sample
`delay` communication steps later; the controller's inputs `object.x`, `object.y`, `object.theta`
hold the latest delivered sample. The noise is drawn from a generator seeded with `seed`, one draw
per sample in order, so that a run is reproducible. The plant's recorded `object.*` stay the true pose."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

POSE = ("object.x", "object.y", "object.theta")


@dataclass(frozen=True)
class PoseSensor:
    """Noise, latency and sample rate of the measured pose."""

    sigma: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """Standard deviation of the white noise on x, y (m) and theta (rad)."""
    delay: int = 0
    """Latency in whole communication steps (>= 0)."""
    period: float = 0.0
    """Sample-and-hold period, s: a whole number of communication steps; 0 samples at every step."""
    seed: int = 0

    def __post_init__(self) -> None:
        if len(self.sigma) != 3 or not all(np.isfinite(s) and s >= 0 for s in self.sigma):
            raise ValueError(f"pose sensor sigma {self.sigma} must be three finite numbers >= 0")
        if not (isinstance(self.delay, int) and self.delay >= 0):
            raise ValueError(f"pose sensor delay {self.delay} must be a whole number of steps >= 0")
        if not (np.isfinite(self.period) and self.period >= 0):
            raise ValueError(f"pose sensor period {self.period} s must be finite and >= 0")

    def every(self, h: float) -> int:
        """The sample period in communication steps of `h` s; ValueError unless a whole number."""
        m = max(1, round(self.period / h))
        if self.period and abs(m * h - self.period) > 1e-9 * self.period:
            raise ValueError(f"pose sensor period {self.period} s is not a whole number of {h} s steps")
        return m


class Measurement:
    """The sensor at run time: `deliver(k, pose)` takes the true pose at communication point k
    (k = 0, 1, ... in order) and returns the pose the controller receives there."""

    def __init__(self, sensor: PoseSensor, h: float):
        self.sigma, self.delay, self.every = np.asarray(sensor.sigma, dtype=float), sensor.delay, sensor.every(h)
        self.rng = np.random.default_rng(sensor.seed)
        self.pending: list[tuple[int, np.ndarray]] = []  # samples taken, not yet delivered: (arrival k, value)
        self.held = np.zeros(3)

    def deliver(self, k: int, pose: np.ndarray) -> np.ndarray:
        if k % self.every == 0:
            self.pending.append((k + self.delay, pose + self.sigma * self.rng.standard_normal(3)))
        if k == 0:
            self.held = self.pending[0][1]  # before the first delivery: the first sample
        while self.pending and self.pending[0][0] <= k:
            self.held = self.pending.pop(0)[1]
        return self.held
