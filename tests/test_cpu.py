"""lexpol.cpu: bf16 only where the CPU computes it in hardware."""

import pytest
import torch

from lexpol import cpu


@pytest.fixture()
def no_native_bf16(monkeypatch):
    monkeypatch.setattr(cpu, "bf16_is_native", lambda: False)
    monkeypatch.delenv("LEXPOL_BF16", raising=False)


def test_bf16_falls_back_to_fp32_with_a_warning_on_a_cpu_without_it(no_native_bf16, monkeypatch):
    with pytest.warns(RuntimeWarning, match="no bf16 in hardware.*running fp32"):
        assert cpu.use_bf16(True) is False
    assert cpu.use_bf16(False) is False
    assert cpu.use_bf16(True, "cuda") is True
    monkeypatch.setenv("LEXPOL_BF16", "emulated")
    assert cpu.use_bf16(True) is True


def test_a_native_cpu_gets_bf16(monkeypatch):
    monkeypatch.setattr(cpu, "bf16_is_native", lambda: True)
    monkeypatch.delenv("LEXPOL_BF16", raising=False)
    assert cpu.use_bf16(True) is True


def test_sac_asked_for_bf16_runs_fp32_where_it_would_be_emulated(no_native_bf16):
    from lexpol.sac import SAC, SACConfig

    cfg = SACConfig(num_experts=2, expert_hidden=(16,), critic_hidden=(16,), bf16=True,
                    device="cpu")
    with pytest.warns(RuntimeWarning):
        agent = SAC(cfg, torch.randn(2, 384))
    assert agent.bf16 is False
    with agent._autocast():
        assert not torch.is_autocast_cpu_enabled()
