"""Plain descriptions of observation and action spaces, shaped like Gymnasium's Box, Discrete
and MultiDiscrete (shape, dtype, bounds, n), so that code written against Gymnasium can read
them without gymnasium installed. gymnasium.spaces.Box(space.low, space.high, dtype=space.dtype)
turns one into the real thing where gymnasium is present."""

import numpy as np


class Box:
    """A box of floats: every element between low and high (inf = unbounded)."""

    def __init__(self, low, high, dtype=np.float32):
        self.low = np.asarray(low, dtype=dtype)
        self.high = np.asarray(high, dtype=dtype)
        self.shape = self.low.shape
        self.dtype = np.dtype(dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self):
        return f"Box(shape={self.shape}, dtype={self.dtype})"


class Discrete:
    """The integers 0 .. n-1."""

    def __init__(self, n):
        self.n = int(n)
        self.shape = ()
        self.dtype = np.dtype(np.int64)
        self.start = 0

    def contains(self, x):
        return isinstance(x, (int, np.integer)) and 0 <= int(x) < self.n

    def sample(self, rng=None):
        return int((rng or np.random.default_rng()).integers(self.n))

    def __repr__(self):
        return f"Discrete({self.n})"


class MultiDiscrete:
    """One Discrete(n) per env of a VectorEnv: nvec = [n] * num_envs."""

    def __init__(self, nvec):
        self.nvec = np.asarray(nvec, dtype=np.int64)
        self.shape = self.nvec.shape
        self.dtype = np.dtype(np.int64)

    def sample(self, rng=None):
        return (rng or np.random.default_rng()).integers(self.nvec)

    def __repr__(self):
        return f"MultiDiscrete({self.nvec.tolist()})"
