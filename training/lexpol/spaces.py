"""The scenes' observation and action sizes and the observation check; no simulator is imported.

MetaWorld's observation is 39-d (hand position, gripper opening, two objects' positions and
quaternions, the previous frame of the same, the goal), its action 4-d in [-1, 1]. The T-maze's
sizes are :data:`lexpol.tmaze_env.OBS_DIM` and :data:`~lexpol.tmaze_env.ACT_DIM`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["ACT_DIM", "OBS_DIM", "InvalidObservationError", "check_observation"]

OBS_DIM = 39
"""MetaWorld's observation size."""
ACT_DIM = 4
"""MetaWorld's action size."""


class InvalidObservationError(ValueError):
    """An observation with the wrong shape or non-finite values."""


def check_observation(obs: np.ndarray, dim: int = OBS_DIM) -> np.ndarray:
    """Return ``obs`` as float32, or raise :class:`InvalidObservationError` naming the problem."""
    arr = np.asarray(obs)
    if arr.shape[-1:] != (dim,):
        raise InvalidObservationError(f"observation has shape {arr.shape}, expected (..., {dim})")
    bad = ~np.isfinite(arr)
    if bad.any():
        idx = np.argwhere(bad)[:5].tolist()
        raise InvalidObservationError(f"observation contains NaN or inf at index {idx}")
    return arr.astype(np.float32, copy=False)
