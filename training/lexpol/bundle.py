"""The policy bundle: one directory that holds a servable gated policy.

Layout::

    BUNDLE/
      manifest.json         # format, sizes, encoder, expert specs, gate spec, catalogue version
      weights.safetensors   # gate.* (and experts.* for network experts)
      experts.pt            # only for the torchscript kind
      base/                 # only for a residual policy: the bundle it corrects

A residual bundle (``"residual": {"scale": s}`` in the manifest) acts
``clip(base(obs, ctx) + s * own(obs, ctx), -1, 1)``: its own gated experts learned a correction
of the policy in ``base/`` (SAC's ``residual_over``), which shares its encoder.

Expert kinds: ``scripted`` (MetaWorld's controllers, by task name), ``network`` (Gaussian
experts, weights in the safetensors file) and two that run a user's code, so that they load only
with ``allow_code=True`` (the gating node's ``allow_code_experts``): ``torchscript``
(``experts.pt``, a TorchScript module) and ``python`` (``"entry": "module:function"``, imported
from the Python path). Code experts map observations ``(B, obs_dim)`` to actions ``(k, B,
act_dim)`` and are checked for those sizes at load.

``save_bundle`` writes it, ``load_bundle`` validates it (a path, or the name of a bundle committed
under ``training/bundles/``, see :data:`COMMITTED_BUNDLES`) and returns a :class:`GatedPolicy`,
refusing a bundle whose files, sizes, encoder or catalogue major version do not fit, with a
:class:`BundleError` that names the mismatch.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
from safetensors.torch import load_file, save_file

from lexpol.catalogue import load_catalogue
from lexpol.experts import (
    CodeExperts,
    FrozenExperts,
    NetworkExperts,
    ScriptedExperts,
    import_function,
)
from lexpol.models import GatingNetwork, GaussianExperts
from lexpol.spaces import ACT_DIM, OBS_DIM, check_observation

__all__ = [
    "BUNDLE_FORMAT", "COMMITTED_BUNDLES", "FACTORED_FORMAT", "BundleError", "GatedAction",
    "GatedPolicy", "check_residual_scale", "committed_bundles", "load_bundle", "read_manifest",
    "residual_action", "resolve_bundle", "save_bundle",
]

BUNDLE_FORMAT = "lexpol-bundle/1"
FACTORED_FORMAT = "lexpol-bundle/2"
"""The format of a bundle whose gate is class-factored (``"classes"`` in its gate spec): a
reader of format 1 would score the classes as experts, so such a bundle says so."""
MANIFEST = "manifest.json"
WEIGHTS = "weights.safetensors"
TORCHSCRIPT = "experts.pt"
BASE = "base"
CODE_KINDS = ("torchscript", "python")
COMMITTED_BUNDLES = Path(__file__).resolve().parent.parent / "bundles"
"""The bundles that ship with lexpol (``training/bundles``), loadable by name."""


class BundleError(ValueError):
    """A policy bundle that is missing, malformed or does not fit what it is loaded for."""


@dataclass(frozen=True)
class GatedAction:
    """One answer of the gated policy for a batch of observations."""

    action: np.ndarray
    """Final blended actions ``(B, act_dim)``."""
    expert_actions: np.ndarray
    """Every expert's action ``(k, B, act_dim)``."""
    weights: np.ndarray
    """Gate weights ``(B, k)``."""


class GatedPolicy:
    """Frozen experts plus a language gate, ready to serve.

    :param experts: the experts (scripted or network).
    :param gate: the gating network.
    :param encoder_id: id of the text encoder the gate was trained on.
    :param tasks: task names the policy was trained on (for reports).
    :param metadata: free-form training/provenance information stored in the manifest.
    :param base: for a residual policy, the policy whose action this one's corrects.
    :param residual_scale: with ``base``, the weight of this policy's action in the sum.
    """

    def __init__(
        self,
        experts: FrozenExperts | NetworkExperts,
        gate: GatingNetwork,
        encoder_id: str,
        tasks: tuple[str, ...] = (),
        metadata: dict[str, Any] | None = None,
        obs_dim: int = OBS_DIM,
        act_dim: int = ACT_DIM,
        base: GatedPolicy | None = None,
        residual_scale: float = 0.0,
    ) -> None:
        if experts.k != gate.k:
            raise BundleError(f"{experts.k} experts but the gate has {gate.k} outputs")
        if gate.n_classes is not None and gate.n_classes != len(tasks):
            raise BundleError(f"a class-factored gate has one class per trained task: "
                              f"{gate.n_classes} classes, {len(tasks)} tasks")
        if base is not None:
            if (base.encoder_id, base.gate.ctx_dim) != (encoder_id, gate.ctx_dim):
                raise BundleError(f"the base policy's encoder {base.encoder_id!r} "
                                  f"({base.gate.ctx_dim}-d) is not the residual's {encoder_id!r} "
                                  f"({gate.ctx_dim}-d)")
            check_residual_scale(residual_scale)
        self.base, self.residual_scale = base, float(residual_scale)
        self.experts, self.gate = experts, gate.eval()
        self.encoder_id, self.tasks = encoder_id, tasks
        self.metadata = metadata or {}
        if isinstance(experts, NetworkExperts):
            obs_dim, act_dim = experts.net.obs_dim, experts.net.act_dim
        self.obs_dim, self.act_dim = obs_dim, act_dim

    @property
    def expert_names(self) -> tuple[str, ...]:
        return self.experts.names

    @torch.no_grad()
    def gate_weights(self, ctx: np.ndarray, obs: np.ndarray | None = None) -> np.ndarray:
        """Gate weights ``(B, k)`` for context embeddings ``(B, ctx_dim)`` (and states)."""
        ctx_t = torch.as_tensor(np.atleast_2d(ctx), dtype=torch.float32)
        obs_t = None if obs is None else torch.as_tensor(np.atleast_2d(obs), dtype=torch.float32)
        return self.gate(ctx_t, obs_t).numpy()

    def task_probabilities(self, ctx: np.ndarray) -> np.ndarray | None:
        """For a class-factored gate, its probability of each trained task ``(B, len(tasks))``
        for context embeddings ``(B, ctx_dim)``; ``None`` for a gate that scores experts."""
        if self.gate.n_classes is None:
            return None
        with torch.no_grad():
            ctx_t = torch.as_tensor(np.atleast_2d(ctx), dtype=torch.float32)
            return self.gate.class_probabilities(ctx_t).numpy()

    def act(self, obs: np.ndarray, ctx: np.ndarray,
            weights: np.ndarray | None = None) -> GatedAction:
        """Blend the experts' actions for ``obs (B, obs_dim)`` under contexts ``(B, ctx_dim)``.

        :param weights: gate weights ``(k,)`` or ``(B, k)`` computed earlier for ``ctx`` (a
            context-only gate gives the same weights at every step; servers cache them).
        Raises :class:`~lexpol.spaces.InvalidObservationError` on NaN/inf or a wrong shape.
        """
        obs = np.atleast_2d(check_observation(obs, self.obs_dim))
        if weights is None or self.gate.state_dim:
            ctx = np.array(np.broadcast_to(np.atleast_2d(ctx), (len(obs), self.gate.ctx_dim)))
            weights = self.gate_weights(ctx, obs if self.gate.state_dim else None)
        else:
            weights = np.broadcast_to(np.atleast_2d(weights), (len(obs), self.gate.k))
        final, per_expert = self.experts.blend(weights, obs)
        if self.base is not None:
            final = residual_action(self.base, self.residual_scale, obs, ctx, final)
        return GatedAction(action=final, expert_actions=per_expert, weights=weights)


def check_residual_scale(scale: float) -> None:
    """Refuse a residual policy's scale outside (0, 2]."""
    if not 0.0 < scale <= 2.0:
        raise BundleError(f"residual scale {scale} is not in (0, 2]")


def residual_action(base: GatedPolicy, scale: float, obs: np.ndarray, ctx: np.ndarray,
                    correction: np.ndarray) -> np.ndarray:
    """A residual policy's action: ``clip(base's action + scale x correction, -1, 1)``."""
    return np.clip(base.act(obs, ctx).action + scale * correction, -1.0, 1.0)


def save_bundle(policy: GatedPolicy, path: str | Path) -> Path:
    """Write ``policy`` as a bundle directory at ``path`` (created or overwritten)."""
    path = Path(path)
    path.mkdir(parents=True, exist_ok=True)
    gate = policy.gate
    tensors = {f"gate.{k}": v.detach().contiguous() for k, v in gate.state_dict().items()}
    if isinstance(policy.experts, NetworkExperts):
        net = policy.experts.net
        expert_spec = {"kind": "network", "names": list(policy.expert_names),
                       "hidden": list(net.hidden)}
        tensors |= {f"experts.{k}": v.detach().contiguous() for k, v in net.state_dict().items()}
    elif isinstance(policy.experts, ScriptedExperts):
        expert_spec = {"kind": "scripted", "names": list(policy.expert_names)}
    elif isinstance(policy.experts, CodeExperts):
        fn = policy.experts.fn
        if isinstance(fn, torch.jit.ScriptModule):
            fn.save(str(path / TORCHSCRIPT))
            expert_spec = {"kind": "torchscript", "names": list(policy.expert_names),
                           "file": TORCHSCRIPT}
        else:
            entry = f"{fn.__module__}:{fn.__qualname__}"
            expert_spec = {"kind": "python", "names": list(policy.expert_names), "entry": entry}
    else:
        raise BundleError(f"cannot save experts of type {type(policy.experts).__name__}")
    manifest = {
        "format": FACTORED_FORMAT if gate.n_classes else BUNDLE_FORMAT,
        "catalogue_version": load_catalogue().version,
        "encoder": {"id": policy.encoder_id, "embedding_dim": gate.ctx_dim},
        "obs_dim": policy.obs_dim,
        "act_dim": policy.act_dim,
        "experts": expert_spec,
        "gate": {"hidden": list(gate.hidden), "state_dim": gate.state_dim,
                 "head": list(gate.head_sizes) if gate.head_sizes else None}
                | ({"classes": gate.class_expert.tolist()} if gate.n_classes else {}),
        "tasks": list(policy.tasks),
        "metadata": policy.metadata,
    }
    if policy.base is not None:
        save_bundle(policy.base, path / BASE)
        manifest["residual"] = {"scale": policy.residual_scale, "base": BASE}
    save_file(tensors, str(path / WEIGHTS))
    (path / MANIFEST).write_text(json.dumps(manifest, indent=2) + "\n")
    return path


def _require(cond: bool, msg: str) -> None:
    if not cond:
        raise BundleError(msg)


def committed_bundles() -> list[str]:
    """Names of the bundles under :data:`COMMITTED_BUNDLES`."""
    if not COMMITTED_BUNDLES.is_dir():
        return []
    return sorted(p.name for p in COMMITTED_BUNDLES.iterdir() if (p / MANIFEST).is_file())


def resolve_bundle(path_or_name: str | Path) -> Path:
    """A bundle directory: ``path_or_name`` itself, or the committed bundle of that name."""
    path = Path(path_or_name)
    if path.exists() or len(path.parts) != 1:
        return path
    committed = COMMITTED_BUNDLES / path
    if (committed / MANIFEST).is_file():
        return committed
    raise BundleError(f"no bundle {str(path_or_name)!r}: not a directory, nor a committed bundle "
                      f"({', '.join(committed_bundles()) or 'none'})")


def read_manifest(path: str | Path) -> dict:
    """A bundle's manifest alone (no weights, no torch modules): what a server needs to know
    before loading it (its tasks, its encoder)."""
    path = resolve_bundle(path)
    try:
        return json.loads((path / MANIFEST).read_text())
    except (OSError, json.JSONDecodeError) as e:
        raise BundleError(f"bundle {path}: {MANIFEST} is unreadable ({e})") from None


def load_bundle(
    path: str | Path,
    *,
    encoder_id: str | None = None,
    embedding_dim: int | None = None,
    obs_dim: int = OBS_DIM,
    act_dim: int = ACT_DIM,
    allow_code: bool = False,
) -> GatedPolicy:
    """Load and validate a bundle.

    :param path: the bundle directory, or the name of a committed bundle.
    :param encoder_id: refuse a bundle trained on another encoder (``None``: accept any).
    :param embedding_dim: refuse a bundle whose embedding size differs (``None``: accept any).
    :param obs_dim: observation size of the scene it will drive (MetaWorld's by default).
    :param act_dim: action size of the scene it will drive.
    :param allow_code: load experts that are code (``torchscript``, ``python``); refused
        otherwise, as a bundle from elsewhere should not run code unasked.
    """
    path = resolve_bundle(path)
    _require(path.is_dir(), f"bundle {path} is not a directory")
    for name in (MANIFEST, WEIGHTS):
        _require((path / name).is_file(), f"bundle {path} is missing {name}")
    try:
        manifest = json.loads((path / MANIFEST).read_text())
    except json.JSONDecodeError as e:
        raise BundleError(f"bundle {path}: {MANIFEST} is not valid JSON ({e})") from None
    _require(manifest.get("format") in (BUNDLE_FORMAT, FACTORED_FORMAT),
             f"bundle {path}: format {manifest.get('format')!r}, expected {BUNDLE_FORMAT!r} "
             f"or {FACTORED_FORMAT!r}")
    try:
        enc, exp, gate_spec = manifest["encoder"], manifest["experts"], manifest["gate"]
        b_obs, b_act = manifest["obs_dim"], manifest["act_dim"]
        version = manifest["catalogue_version"]
    except KeyError as e:
        raise BundleError(f"bundle {path}: {MANIFEST} lacks the field {e}") from None
    _require(b_obs == obs_dim, f"bundle {path}: observation size {b_obs}, the scene has {obs_dim}")
    _require(b_act == act_dim, f"bundle {path}: action size {b_act}, the scene has {act_dim}")
    _require(encoder_id is None or enc["id"] == encoder_id,
             f"bundle {path}: trained on encoder {enc['id']!r}, but {encoder_id!r} is in use")
    _require(embedding_dim is None or enc["embedding_dim"] == embedding_dim,
             f"bundle {path}: embedding size {enc['embedding_dim']}, the encoder gives "
             f"{embedding_dim}")
    catalogue = load_catalogue()
    _require(str(version).split(".")[0] == catalogue.version.split(".")[0],
             f"bundle {path}: task catalogue version {version!r}, installed is "
             f"{catalogue.version!r} (a bundle loads under the same major version only)")
    try:
        tensors = load_file(str(path / WEIGHTS))
    except Exception as e:  # safetensors raises its own error types for corrupt files
        raise BundleError(f"bundle {path}: {WEIGHTS} is unreadable ({e})") from None

    names = exp["names"]
    classes = gate_spec.get("classes")
    _require((classes is not None) == (manifest["format"] == FACTORED_FORMAT),
             f"bundle {path}: format {manifest['format']!r} with "
             f"{'a' if classes is not None else 'no'} gate \"classes\" list (format "
             f"{FACTORED_FORMAT!r} is the one for a class-factored gate)")
    try:
        gate = GatingNetwork(enc["embedding_dim"], len(names), gate_spec["hidden"],
                             gate_spec["state_dim"], gate_spec.get("head"), classes)
    except (TypeError, ValueError) as e:
        raise BundleError(f"bundle {path}: its gate's \"classes\" do not fit its "
                          f"{len(names)} experts ({e})") from None
    _load_state(gate, tensors, "gate.", path)
    if exp["kind"] == "scripted":
        unknown = [n for n in names if n not in catalogue.tasks]
        _require(not unknown, f"bundle {path}: unknown scripted experts {unknown}")
        experts: FrozenExperts | NetworkExperts = ScriptedExperts(names)
    elif exp["kind"] == "network":
        net = GaussianExperts(len(names), b_obs, b_act, exp["hidden"])
        _load_state(net, tensors, "experts.", path)
        experts = NetworkExperts(net, names)
    elif exp["kind"] in CODE_KINDS:
        _require(allow_code, f"bundle {path}: its experts are code ({exp['kind']}); load it "
                 "with allow_code (the gating node's allow_code_experts:=true) if you trust it")
        try:
            fn = (torch.jit.load(str(path / exp.get("file", TORCHSCRIPT)), map_location="cpu")
                  if exp["kind"] == "torchscript" else import_function(exp["entry"]))
            experts = CodeExperts(fn, names, b_obs, b_act)
        except Exception as e:  # import, TorchScript or size errors: all named
            raise BundleError(f"bundle {path}: its {exp['kind']} experts do not load or do not "
                              f"fit ({type(e).__name__}: {e})") from None
    else:
        raise BundleError(f"bundle {path}: unknown expert kind {exp['kind']!r}")
    base, scale = None, 0.0
    if "residual" in manifest:
        residual = manifest["residual"]
        base_dir = path / residual.get("base", BASE)
        _require(base_dir.is_dir(), f"bundle {path}: a residual policy without its base "
                 f"({base_dir} is missing)")
        base = load_bundle(base_dir, encoder_id=enc["id"], embedding_dim=enc["embedding_dim"],
                           obs_dim=obs_dim, act_dim=act_dim, allow_code=allow_code)
        scale = residual.get("scale", 0.0)
    try:
        return GatedPolicy(experts, gate, enc["id"], tuple(manifest.get("tasks", ())),
                           manifest.get("metadata", {}), b_obs, b_act, base, scale)
    except BundleError as e:
        raise BundleError(f"bundle {path}: {e}") from None


def _load_state(module: torch.nn.Module, tensors: dict, prefix: str, path: Path) -> None:
    state = {k[len(prefix):]: v for k, v in tensors.items() if k.startswith(prefix)}
    expected = module.state_dict()
    missing = sorted(set(expected) - set(state))
    _require(not missing,
             f"bundle {path}: {WEIGHTS} is missing tensors {[prefix + m for m in missing]}")
    for key, tensor in expected.items():
        got = tuple(state[key].shape)
        _require(got == tuple(tensor.shape),
                 f"bundle {path}: tensor {prefix}{key} has shape {got}, the manifest implies "
                 f"{tuple(tensor.shape)}")
    module.load_state_dict(state, strict=False)
