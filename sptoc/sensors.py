"""The sensors of a run: heading and yaw-rate noise, the compass's resolution, a measurement delay.

The paper's controllers measure the heading, the surge speed and the yaw rate exactly
(:data:`IDEAL`). A :class:`Sensors` record adds, per sample, in this order:

1. white Gaussian noise on the heading (standard deviation ``heading_noise``, rad) and on the
   yaw rate (``rate_noise``, rad/s), drawn up front for the whole run from
   ``numpy.random.default_rng(seed)`` (:meth:`Sensors.noise`): both simulation paths take the
   same array, the compiled one as an input sequence of its rollout. The unit draws of the
   last few (seed, samples) are kept (:func:`unit_noise`): the runs of a sweep share their
   seed, so a sweep draws each (seed, samples) once (the draw's cost: ``docs/performance.md``);
2. the heading rounded to the compass's resolution ``quantisation`` (rad; generated
   ``quantise``);
3. a delay of ``delay`` samples: the controller at t_k sees the measurements taken at
   t_(k-delay) (before the run: those of the initial state).

These are user settings (the vehicle's sensors), not readings of the paper. Zero noise, no
quantisation and no delay is the ideal run exactly (:attr:`Sensors.ideal`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np


@lru_cache(maxsize=4)
def unit_noise(seed: int, samples: int) -> np.ndarray:
    """``samples`` x 2 standard normal numbers from ``numpy.random.default_rng(seed)``, in the
    order it draws them (row by row), read-only: drawn once per (seed, samples) and kept.

    Parameters
    ----------
    seed : int
        The generator's seed.
    samples : int
        Rows to draw (one per sample of the run).

    Returns
    -------
    numpy.ndarray
        Shape (samples, 2), not writeable: column 0 for the heading, 1 for the yaw rate.
    """
    out = np.empty((samples, 2))
    np.random.default_rng(seed).standard_normal(out=out)
    out.flags.writeable = False
    return out


@dataclass(frozen=True)
class Sensors:
    heading_noise: float = 0.0  # standard deviation (rad)
    rate_noise: float = 0.0  # standard deviation (rad/s)
    quantisation: float = 0.0  # the heading's resolution (rad); 0 = exact
    delay: int = 0  # samples
    seed: int = 0  # of the noise

    @property
    def noisy(self) -> bool:
        return self.heading_noise > 0.0 or self.rate_noise > 0.0

    @property
    def ideal(self) -> bool:
        return not self.noisy and self.quantisation == 0.0 and self.delay == 0

    def noise(self, samples: int) -> np.ndarray:
        """The (heading, yaw rate) noise of ``samples`` samples, shape (samples, 2): the unit
        draws of :func:`unit_noise` times the standard deviations (a new array).

        Parameters
        ----------
        samples : int
            Samples of the run.

        Returns
        -------
        numpy.ndarray
            Shape (samples, 2): heading noise (rad), yaw-rate noise (rad/s).
        """
        return unit_noise(self.seed, samples) * np.array([self.heading_noise, self.rate_noise])


IDEAL = Sensors()
