# SACConfig
# Which trainer reads this config: ``sac`` (this one) or ``gate``.
algorithm: "sac"
# Actor: ``lexpol`` (gated experts), ``care``, ``lexpol_care`` (both mixtures, each with its own gate), ``film``, or the one-hot ``mtsac``, ``soft_modularization``, ``amesac``.
method: "lexpol_care"
# CARE's number of state encoders (paper: 6 for MT10, 10 for MT50).
num_encoders: 6
# Tasks to train on: ``MT10``, ``MT50`` or one task name.
benchmark: "MT10"
# Text encoder id or local Hugging Face model folder.
encoder: "all-MiniLM-L6-v2"
# k, the number of sub-policies (LEXPOL) or of attended experts (AMESAC).
num_experts: 4
# Hidden sizes of each expert (paper: three layers of 400).
expert_hidden: [400, 400, 400]
# Hidden sizes of each Q network.
critic_hidden: [400, 400, 400]
# Hidden sizes of the gating MLP (paper: two layers of 50).
gate_hidden: [50, 50]
# Hidden sizes of the trainable context head (``None``: no head).
head: null
# Feed the state to the gate besides the context.
gate_uses_state: false
# Bundle whose network experts initialise the actor's experts.
experts_from: null
# Keep the experts fixed and learn only the gate (needs ``experts_from``).
freeze_experts: false
# Environment steps per task.
total_steps: 100000
# Uniform-random exploration steps per task before learning.
init_steps: 1500
# Transitions sampled from each task's replay per update.
batch_per_task: 128
# Replay capacity per task.
buffer_per_task: 100000
# Adam learning rate of the actor.
actor_lr: 0.0003
# Adam learning rate of the critics.
critic_lr: 0.0003
# Adam learning rate of the temperature.
alpha_lr: 0.0003
# Adam betas of all optimisers.
betas: [0.9, 0.999]
# Adam as one fused kernel (the same update; torch's CPU default loops over tensors).
fused_adam: true
# ``torch.compile`` the update: ~1.2x faster at batch 1280 on this CPU, ~10-20 s to compile.
compile: true
# Discount factor.
discount: 0.99
# Polyak factor of the target critics.
tau: 0.005
# Initial entropy temperature.
init_temperature: 1.0
# One learned temperature per task (CARE) instead of one for all.
per_task_alpha: true
# Entropy the temperature steers the policy to (``None``: minus the action size).
target_entropy: null
# Episode length.
episode_steps: 150
# Evaluate every this many steps per task.
eval_every: 10000
# Episodes per task per evaluation.
eval_episodes: 10
# Write a resumable checkpoint every this many steps per task.
checkpoint_every: 5000
# bf16 autocast for forward passes (CPU AMX or CUDA).
bf16: true
# ``auto`` (CUDA when present), ``cpu`` or ``cuda``.
device: "auto"
# Seed of torch, numpy and the envs.
seed: 0
# Use only torch's deterministic algorithms (and one thread), so that a run can be replayed exactly on the same machine; other machines may still differ (their kernels).
deterministic: false
# Where curve, checkpoint and bundle are written.
out_dir: "/work/lexpol-runs/mt10-100k/lexpol_care/seed0"
