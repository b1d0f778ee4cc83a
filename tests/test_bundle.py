import json
import shutil

import numpy as np
import pytest
import torch

from lexpol.bundle import BundleError, GatedPolicy, load_bundle, save_bundle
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
