"""The observation and action spaces: gymnasium.spaces.Box when gymnasium is importable,
else a small Box with the same attributes (low, high, shape, dtype, sample, contains)."""

import numpy as np

try:
    from gymnasium.spaces import Box  # noqa: F401
except ImportError:

    class Box:
        """A box [low, high] of float arrays (the part of gymnasium.spaces.Box ecodrive uses)."""

        def __init__(self, low, high, shape=None, dtype=np.float64, seed=None):
            self.dtype = np.dtype(dtype)
            if shape is None:
                shape = np.shape(low) if np.ndim(low) else np.shape(high)
            self.shape = tuple(shape)
            self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
            self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()
            self._rng = np.random.default_rng(seed)

        def seed(self, seed=None):
            self._rng = np.random.default_rng(seed)

        def sample(self):
            """Uniform in the box where it is bounded; normal where a side is infinite."""
            low = np.where(np.isfinite(self.low), self.low, -1.0)
            high = np.where(np.isfinite(self.high), self.high, 1.0)
            x = self._rng.uniform(low, high, size=self.shape)
            unbounded = ~np.isfinite(self.low) | ~np.isfinite(self.high)
            x = np.where(unbounded, self._rng.normal(size=self.shape), x)
            return np.clip(x, self.low, self.high).astype(self.dtype)

        def contains(self, x):
            x = np.asarray(x)
            return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

        def __contains__(self, x):
            return self.contains(x)

        def __repr__(self):
            return f"Box({self.low}, {self.high}, {self.shape}, {self.dtype})"
