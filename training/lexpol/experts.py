"""Frozen experts: MetaWorld's scripted controllers, or trained Gaussian networks.

Both kinds answer ``actions(obs) -> (k, B, act_dim)`` in [-1, 1] and ``blend(weights, obs)``:
* scripted experts are deterministic ``obs -> action`` controllers; their actions are blended
  in action space, ``a = sum_i w_i a_i``;
* network experts blend pre-squash means, ``a = tanh(sum_i w_i mu_i)`` (see
  :mod:`lexpol.models`), so the blended action is the deterministic action of SAC's blended
  distribution.
Either way a one-hot gate reproduces its expert's action exactly.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Protocol

import numpy as np
import torch

from lexpol.catalogue import load_catalogue
from lexpol.models import ExpertMeans, GaussianExperts, blend
from lexpol.spaces import ACT_DIM

__all__ = ["CodeExperts", "FrozenExperts", "NetworkExperts", "ScriptedExperts", "import_function"]


def _ignore_gain_warnings() -> None:
    """MetaWorld's controllers warn, on most steps, that their gains exceed the action range
    (actions are clipped). The filter goes first in the list: ``warnings.warn`` walks the filters
    up to the one that matches, each call (8 per MT10 step; later imports add filters). Called
    where the controllers are built, their only source here."""
    warnings.filterwarnings("ignore", message="Constant\\(s\\) may be too high")


class FrozenExperts(Protocol):
    """What the gate trainer and the served policy need from a set of frozen experts."""

    names: tuple[str, ...]

    @property
    def k(self) -> int: ...

    def actions(self, obs: np.ndarray, which: np.ndarray | None = None) -> np.ndarray:
        """Expert actions ``(k, B, act_dim)`` for ``obs (B, obs_dim)``.

        With ``which`` (``(B,)`` expert indices) only that expert runs per row; the result is
        then ``(B, act_dim)``.
        """
        ...

    def blend(self, weights: np.ndarray, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(final actions (B, act_dim), expert actions (k, B, act_dim))``."""
        ...


class ActionSpaceBlend:
    """``blend`` for experts that have actions but no distribution (code experts): the
    gate-weighted sum of their actions, ``a = sum_i w_i a_i``."""

    def blend(self, weights: np.ndarray, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        per_expert = self.actions(obs)
        return np.einsum("bk,kbd->bd", weights, per_expert), per_expert


class ScriptedExperts:
    """MetaWorld's scripted controllers as frozen experts, named by their task.

    ``blend`` runs only the controllers with a nonzero weight on some row: one whose weight is
    exactly 0 adds nothing to ``sum_i w_i a_i``, and its actions come back NaN (not computed). A
    sharp gate's softmax underflows to exact zeros: the MT50 scripted gate puts all its weight on
    one of the 50 controllers, so a served step runs one, with the same final action as all 50.

    :param tasks: task names whose scripted controller becomes an expert, in order.
    """

    def __init__(self, tasks: Sequence[str]) -> None:
        import metaworld.policies as mw_policies

        _ignore_gain_warnings()
        catalogue = load_catalogue()
        self.names = tuple(tasks)
        missing = [t for t in self.names if not catalogue.task(t).scripted_policy]
        if missing:
            raise ValueError(f"no scripted controller for {missing}")
        self._policies = [
            getattr(mw_policies, catalogue.task(t).scripted_policy)() for t in self.names
        ]

    @property
    def k(self) -> int:
        return len(self.names)

    def actions(self, obs: np.ndarray, which: np.ndarray | None = None) -> np.ndarray:
        obs = np.asarray(obs, dtype=np.float64)
        # Each call gets its own copy: the door-open/door-close controllers modify the
        # observation they are given in place, which would corrupt every later expert's input.
        if which is not None:
            return np.stack(
                [self._policies[e].get_action(o.copy()) for e, o in zip(which, obs, strict=True)]
            ).clip(-1.0, 1.0)
        return self._run(np.arange(self.k), obs)

    def blend(self, weights: np.ndarray, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        used = np.flatnonzero((weights != 0).any(0))
        acts = self._run(used, np.asarray(obs, dtype=np.float64))
        per_expert = np.full((self.k, *acts.shape[1:]), np.nan)
        per_expert[used] = acts
        return np.einsum("bk,kbd->bd", weights[:, used], acts), per_expert

    def _run(self, experts: np.ndarray, obs: np.ndarray) -> np.ndarray:
        """Actions ``(len(experts), B, act_dim)`` of the controllers indexed by ``experts``."""
        out = np.empty((len(experts), len(obs), ACT_DIM))
        for row, e in zip(out, experts, strict=True):
            get_action = self._policies[e].get_action
            for b, o in enumerate(obs):
                row[b] = get_action(o.copy())
        return np.clip(out, -1.0, 1.0, out=out)


class NetworkExperts:
    """Trained Gaussian experts (frozen), acting deterministically.

    :param experts: the stacked networks; their parameters are frozen here.
    :param names: one name per expert.
    """

    def __init__(self, experts: GaussianExperts, names: Sequence[str]) -> None:
        if len(names) != experts.k:
            raise ValueError(f"{len(names)} names for {experts.k} experts")
        self.net = experts.eval().requires_grad_(False)
        self.names = tuple(names)
        self._fast_means = ExpertMeans(self.net)

    @property
    def k(self) -> int:
        return self.net.k

    def _means(self, obs: np.ndarray) -> torch.Tensor:
        return self._fast_means(torch.as_tensor(obs, dtype=torch.float32))

    def actions(self, obs: np.ndarray, which: np.ndarray | None = None) -> np.ndarray:
        per_expert = torch.tanh(self._means(obs)).numpy()
        if which is not None:
            return per_expert[np.asarray(which), np.arange(len(obs))]
        return per_expert

    @torch.no_grad()
    def blend(self, weights: np.ndarray, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        means = self._means(obs)
        final = torch.tanh(blend(torch.as_tensor(weights, dtype=torch.float32), means))
        return final.numpy(), torch.tanh(means).numpy()


def import_function(entry: str):
    """The callable named by ``module:function`` (or ``module:object.attribute``)."""
    import importlib

    module, sep, attr = entry.partition(":")
    if not sep or not module or not attr:
        raise ValueError(f"{entry!r} is not module:function")
    obj = importlib.import_module(module)
    for part in attr.split("."):
        obj = getattr(obj, part)
    if not callable(obj):
        raise ValueError(f"{entry} is not callable")
    return obj


class CodeExperts(ActionSpaceBlend):
    """Experts that are a user's code: a function ``obs (B, obs_dim) -> actions (k, B,
    act_dim)`` (a TorchScript module or a Python callable), blended in action space like the
    scripted ones. Checked at construction on one zero observation: the answer must have that
    shape and be finite; actions are clipped to [-1, 1].

    :param fn: the experts' function (numpy or torch in; numpy or torch out).
    :param names: one name per expert.
    :param obs_dim: observation size it is given.
    :param act_dim: action size each expert must answer.
    """

    def __init__(self, fn, names: Sequence[str], obs_dim: int, act_dim: int) -> None:
        self.fn, self.names = fn, tuple(names)
        self.torch_in = isinstance(fn, torch.nn.Module)
        out = self.actions(np.zeros((1, obs_dim), np.float32))
        if out.shape != (self.k, 1, act_dim) or not np.isfinite(out).all():
            raise ValueError(f"the experts answer one observation of size {obs_dim} with shape "
                             f"{out.shape} (finite: {bool(np.isfinite(out).all())}); expected "
                             f"{(self.k, 1, act_dim)}, finite")

    @property
    def k(self) -> int:
        return len(self.names)

    @torch.no_grad()
    def actions(self, obs: np.ndarray, which: np.ndarray | None = None) -> np.ndarray:
        obs = np.asarray(obs, np.float32)
        out = self.fn(torch.from_numpy(obs) if self.torch_in else obs)
        out = np.asarray(out.numpy() if isinstance(out, torch.Tensor) else out, np.float32)
        out = out.clip(-1.0, 1.0)
        if which is not None:
            return out[np.asarray(which), np.arange(len(obs))]
        return out
