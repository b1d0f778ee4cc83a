import json
import shutil

import numpy as np
import pytest
import torch

from lexpol.bundle import BundleError, GatedPolicy, load_bundle, save_bundle
from lexpol.catalogue import load_catalogue
from lexpol.experts import NetworkExperts, ScriptedExperts
from lexpol.models import GatingNetwork, GaussianExperts
from lexpol.spaces import InvalidObservationError


@pytest.fixture()
def network_bundle(tmp_path):
    torch.manual_seed(0)
    experts = NetworkExperts(GaussianExperts(3, 39, 4, hidden=(32, 32)), ["a", "b", "c"])
    gate = GatingNetwork(384, 3, head=(50, 50))
    gate.fit_normalizer(torch.randn(10, 384))
    policy = GatedPolicy(experts, gate, "all-MiniLM-L6-v2", ("reach-v3",), {"note": "test"})
    return policy, save_bundle(policy, tmp_path / "net")


def test_network_bundle_round_trip(network_bundle):
    policy, path = network_bundle
    loaded = load_bundle(path, encoder_id="all-MiniLM-L6-v2", embedding_dim=384)
    obs = np.random.default_rng(0).normal(size=(5, 39))
    ctx = np.random.default_rng(1).normal(size=(5, 384)).astype(np.float32)
    a, b = policy.act(obs, ctx), loaded.act(obs, ctx)
    np.testing.assert_array_equal(a.action, b.action)
    np.testing.assert_array_equal(a.weights, b.weights)
    assert loaded.expert_names == ("a", "b", "c") and loaded.metadata == {"note": "test"}


def test_scripted_bundle_round_trip(tmp_path, mt10):
    policy = GatedPolicy(ScriptedExperts(mt10), GatingNetwork(384, 10), "all-MiniLM-L6-v2", mt10)
    loaded = load_bundle(save_bundle(policy, tmp_path / "s"))
    assert loaded.expert_names == tuple(mt10)
    obs = np.random.default_rng(0).uniform(-0.5, 0.5, size=(2, 39))
    ctx = np.ones((2, 384), np.float32)
    np.testing.assert_array_equal(policy.act(obs, ctx).action, loaded.act(obs, ctx).action)


def test_class_factored_bundle_round_trips_as_format_2(tmp_path, mt10):
    gate = GatingNetwork(384, 10, hidden=(), classes=[3, 3, 0, 9])
    gate.fit_normalizer(torch.randn(10, 384))
    policy = GatedPolicy(ScriptedExperts(mt10), gate, "all-MiniLM-L6-v2", mt10[:4])
    path = save_bundle(policy, tmp_path / "f")
    manifest = json.loads((path / "manifest.json").read_text())
    assert manifest["format"] == "lexpol-bundle/2" and manifest["gate"]["classes"] == [3, 3, 0, 9]
    loaded = load_bundle(path)
    ctx = np.random.default_rng(1).normal(size=(3, 384)).astype(np.float32)
    np.testing.assert_array_equal(policy.gate_weights(ctx), loaded.gate_weights(ctx))
    assert (loaded.gate_weights(ctx)[:, [1, 2, 4, 5, 6, 7, 8]] == 0).all()
    probs = loaded.task_probabilities(ctx)  # one class per trained task
    assert probs.shape == (3, 4)
    np.testing.assert_allclose(probs[:, :2].sum(1), loaded.gate_weights(ctx)[:, 3], rtol=1e-5)
    with pytest.raises(BundleError, match="one class per trained task: 4 classes, 10 tasks"):
        GatedPolicy(ScriptedExperts(mt10), gate, "all-MiniLM-L6-v2", mt10)
    edit_manifest(path, lambda m: m.update(tasks=list(mt10)))
    with pytest.raises(BundleError, match="4 classes, 10 tasks"):
        load_bundle(path)
    edit_manifest(path, lambda m: m.update(tasks=list(mt10[:4])))
    edit_manifest(path, lambda m: m["gate"].update(classes=[3, 3, 0, 10]))
    with pytest.raises(BundleError, match=r"gate's \"classes\" do not fit its 10 experts"):
        load_bundle(path)
    edit_manifest(path, lambda m: m["gate"].update(classes=[3, 3, 0, 9, 1]))
    with pytest.raises(BundleError, match=r"tensor gate\.mlp\.0\.weight has shape \(4, 384\)"):
        load_bundle(path)
    edit_manifest(path, lambda m: m.update(format="lexpol-bundle/1"))
    with pytest.raises(BundleError, match="format 'lexpol-bundle/1' with a gate \"classes\" list"):
        load_bundle(path)
    plain = GatedPolicy(ScriptedExperts(mt10), GatingNetwork(384, 10), "all-MiniLM-L6-v2", mt10)
    assert plain.task_probabilities(ctx) is None
    assert json.loads((save_bundle(plain, tmp_path / "plain") / "manifest.json").read_text()
                      )["format"] == "lexpol-bundle/1"


def edit_manifest(path, fn):
    m = json.loads((path / "manifest.json").read_text())
    fn(m)
    (path / "manifest.json").write_text(json.dumps(m))


@pytest.mark.parametrize("damage,message", [
    (lambda p: (p / "manifest.json").unlink(), "missing manifest.json"),
    (lambda p: (p / "weights.safetensors").unlink(), "missing weights.safetensors"),
    (lambda p: (p / "manifest.json").write_text("{not json"), "not valid JSON"),
    (lambda p: (p / "weights.safetensors").write_bytes(b"\x00" * 20), "unreadable"),
    (lambda p: edit_manifest(p, lambda m: m.update(format="other/9")), "format 'other/9'"),
    (lambda p: edit_manifest(p, lambda m: m.update(obs_dim=12)), "observation size 12"),
    (lambda p: edit_manifest(p, lambda m: m.update(act_dim=7)), "action size 7"),
    (lambda p: edit_manifest(p, lambda m: m.pop("gate")), "lacks the field 'gate'"),
    (lambda p: edit_manifest(p, lambda m: m.update(catalogue_version="0.0")),
     "catalogue version '0.0'"),
    (lambda p: edit_manifest(p, lambda m: m["experts"].update(hidden=[64, 64])),
     r"tensor experts\.net\.weights\.0 has shape \(3, 39, 32\)"),
    (lambda p: edit_manifest(p, lambda m: m["experts"].update(names=["a", "b"])),
     r"gate\.mlp\.4\.weight has shape"),
    (lambda p: edit_manifest(p, lambda m: m["experts"].update(kind="magic")),
     "unknown expert kind 'magic'"),
])
def test_bundle_mismatches_are_refused_by_name(network_bundle, damage, message):
    _, path = network_bundle
    damage(path)
    with pytest.raises(BundleError, match=message):
        load_bundle(path)


def test_bundle_of_an_earlier_minor_catalogue_version_loads(network_bundle):
    _, path = network_bundle
    major = load_catalogue().version.split(".")[0]
    edit_manifest(path, lambda m: m.update(catalogue_version=f"{major}.0"))
    assert load_bundle(path).tasks
    edit_manifest(path, lambda m: m.update(catalogue_version=f"{int(major) + 1}.0"))
    with pytest.raises(BundleError, match="same major version only"):
        load_bundle(path)


def test_bundle_refuses_other_encoder(network_bundle):
    _, path = network_bundle
    with pytest.raises(BundleError, match="trained on encoder 'all-MiniLM-L6-v2'"):
        load_bundle(path, encoder_id="bert-base")
    with pytest.raises(BundleError, match="embedding size 384, the encoder gives 768"):
        load_bundle(path, embedding_dim=768)


def test_served_bundle_brings_its_own_encoder(network_bundle):
    from lexpol.bundle_eval import load_served

    _, path = network_bundle
    policy, encoder = load_served(path)
    assert encoder.encoder_id == policy.encoder_id == "all-MiniLM-L6-v2"
    assert encoder.dim == policy.gate.ctx_dim
    edit_manifest(path, lambda m: m["encoder"].update(id="my-encoder"))
    with pytest.raises(BundleError, match="trained on encoder 'my-encoder', which is not here"):
        load_served(path)


def test_bundle_refuses_unknown_scripted_expert(tmp_path, mt10):
    policy = GatedPolicy(ScriptedExperts(mt10[:2]), GatingNetwork(384, 2), "all-MiniLM-L6-v2")
    path = save_bundle(policy, tmp_path / "s")
    edit_manifest(path, lambda m: m["experts"].update(names=["reach-v3", "fly-v9"]))
    with pytest.raises(BundleError, match=r"unknown scripted experts \['fly-v9'\]"):
        load_bundle(path)


def test_missing_directory_is_named(tmp_path):
    with pytest.raises(BundleError, match="is not a directory"):
        load_bundle(tmp_path / "nope")


def test_nan_observation_is_refused(network_bundle):
    policy, _ = network_bundle
    obs = np.zeros((1, 39))
    obs[0, 5] = np.nan
    with pytest.raises(InvalidObservationError, match=r"NaN or inf at index \[\[0, 5\]\]"):
        policy.act(obs, np.zeros(384, np.float32))
    with pytest.raises(InvalidObservationError, match="shape"):
        policy.act(np.zeros((1, 12)), np.zeros(384, np.float32))


def test_copy_of_bundle_dir_loads(network_bundle, tmp_path):
    _, path = network_bundle
    dst = shutil.copytree(path, tmp_path / "copy")
    assert load_bundle(dst).expert_names == ("a", "b", "c")


class _TwoLinearExperts(torch.nn.Module):
    """A user's experts as TorchScript: k=2 linear maps of the observation, squashed."""

    def __init__(self) -> None:
        super().__init__()
        self.a, self.b = torch.nn.Linear(39, 4), torch.nn.Linear(39, 4)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return torch.stack([torch.tanh(self.a(obs)), torch.tanh(self.b(obs))])


def python_experts(obs: np.ndarray) -> np.ndarray:
    """A user's experts as a Python function: push along +x, or along -y."""
    push = np.zeros((len(obs), 4), np.float32)
    return np.stack([push + [1, 0, 0, 0], push + [0, -1, 0, 0]])


def wrong_size_experts(obs: np.ndarray) -> np.ndarray:
    return np.zeros((2, len(obs), 3), np.float32)


@pytest.mark.parametrize("kind", ["torchscript", "python"])
def test_code_experts_round_trip_only_when_allowed(tmp_path, kind):
    from lexpol.experts import CodeExperts

    torch.manual_seed(0)
    fn = torch.jit.script(_TwoLinearExperts()) if kind == "torchscript" else python_experts
    policy = GatedPolicy(CodeExperts(fn, ["first", "second"], 39, 4), GatingNetwork(384, 2),
                         "all-MiniLM-L6-v2")
    path = save_bundle(policy, tmp_path / kind)
    assert json.loads((path / "manifest.json").read_text())["experts"]["kind"] == kind
    with pytest.raises(BundleError, match=f"its experts are code \\({kind}\\).*allow_code"):
        load_bundle(path)
    loaded = load_bundle(path, allow_code=True)
    obs = np.random.default_rng(0).normal(size=(3, 39)).astype(np.float32)
    ctx = np.ones((3, 384), np.float32)
    np.testing.assert_allclose(loaded.act(obs, ctx).action, policy.act(obs, ctx).action,
                               atol=1e-6)
    with torch.no_grad():
        own = fn(torch.from_numpy(obs)).numpy() if kind == "torchscript" else fn(obs)
    one_hot = np.tile([0.0, 1.0], (3, 1))  # the second expert alone: its own action
    np.testing.assert_allclose(loaded.act(obs, ctx, one_hot).action, own[1], atol=1e-6)


def test_code_experts_of_the_wrong_size_are_refused_at_load(tmp_path):
    from lexpol.experts import CodeExperts

    with pytest.raises(ValueError, match=r"shape \(2, 1, 3\).*expected \(2, 1, 4\)"):
        CodeExperts(wrong_size_experts, ["a", "b"], 39, 4)
    policy = GatedPolicy(CodeExperts(python_experts, ["a", "b"], 39, 4), GatingNetwork(384, 2),
                         "all-MiniLM-L6-v2")
    path = save_bundle(policy, tmp_path / "p")
    edit_manifest(path, lambda m: m["experts"].update(entry="test_bundle:wrong_size_experts"))
    with pytest.raises(BundleError, match=r"python experts do not load or do not fit.*\(2, 1, 3\)"):
        load_bundle(path, allow_code=True)
    edit_manifest(path, lambda m: m["experts"].update(entry="no_such_module:f"))
    with pytest.raises(BundleError, match="ModuleNotFoundError"):
        load_bundle(path, allow_code=True)


def test_residual_bundle_acts_as_its_base_plus_the_scaled_correction(tmp_path, mt10):
    """A residual policy's action is clip(base + scale * own) on every row; saved, its base
    travels inside it and it loads to the same actions; a base on another encoder is refused,
    and so is a residual bundle whose base folder is gone."""
    torch.manual_seed(0)
    base_gate = GatingNetwork(384, 10)
    base = GatedPolicy(ScriptedExperts(mt10), base_gate, "all-MiniLM-L6-v2", mt10)
    own = NetworkExperts(GaussianExperts(2, 39, 4, hidden=(16,)), ["r0", "r1"])
    policy = GatedPolicy(own, GatingNetwork(384, 2), "all-MiniLM-L6-v2", mt10, base=base,
                         residual_scale=0.5)
    obs = np.random.default_rng(0).uniform(-0.5, 0.5, size=(6, 39))
    ctx = np.random.default_rng(1).normal(size=(6, 384)).astype(np.float32)
    correction = GatedPolicy(own, policy.gate, "all-MiniLM-L6-v2").act(obs, ctx).action
    expected = np.clip(base.act(obs, ctx).action + 0.5 * correction, -1, 1)
    assert np.abs(correction).max() > 0.01  # the correction is not nothing
    np.testing.assert_allclose(policy.act(obs, ctx).action, expected, atol=1e-6)
    path = save_bundle(policy, tmp_path / "residual")
    assert (path / "base" / "manifest.json").is_file()
    loaded = load_bundle(path, encoder_id="all-MiniLM-L6-v2")
    assert loaded.residual_scale == 0.5 and loaded.base.expert_names == tuple(mt10)
    np.testing.assert_array_equal(loaded.act(obs, ctx).action, policy.act(obs, ctx).action)
    with pytest.raises(BundleError, match="base policy's encoder 'other'"):
        GatedPolicy(own, GatingNetwork(384, 2), "all-MiniLM-L6-v2", base=GatedPolicy(
            ScriptedExperts(mt10), base_gate, "other"), residual_scale=0.5)
    shutil.rmtree(path / "base")
    with pytest.raises(BundleError, match="without its base"):
        load_bundle(path)
