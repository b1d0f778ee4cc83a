# Residual SAC over each task's own scripted controller (the teacher) on the four MT50 tasks where
# MetaWorld's controllers are weakest at 150 steps: the base is training/bundles/mt50-own-weakest,
# a gate that routes each of the four tasks to its own controller, so every rollout starts as the
# teacher's and any gain over the teacher is the correction's. Otherwise as
# mt50-residual-weakest.yaml (over the MT50 scripted gate, which already routes push-back and
# shelf-place to other tasks' controllers that solve them): the envs are given
# clip(base action + 0.5 x the actor's action), the actor's means start at zero, the critics learn
# alone for the first 3,000 steps per task after the 1,500 of warm-up; the anchor keeps the
# correction small.
# Every option not set here has the default printed by `lexpol train --defaults sac`.
algorithm: sac
method: lexpol
benchmark: bin-picking-v3,disassemble-v3,push-back-v3,shelf-place-v3
encoder: all-MiniLM-L6-v2+words
residual_over: training/bundles/mt50-own-weakest
residual_scale: 0.5
num_experts: 4
expert_hidden: [256, 256]
critic_hidden: [256, 256, 256]
init_steps: 1500
actor_delay: 3000
actor_lr: 1.0e-4
init_temperature: 0.1
anchor_weight: 0.1
init_log_std: -1.6
total_steps: 20000
eval_every: 2500
eval_episodes: 10
seed: 0
out_dir: runs/mt50-residual-own-weakest
