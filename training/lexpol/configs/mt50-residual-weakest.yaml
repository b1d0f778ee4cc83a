# Residual SAC over the MT50 scripted gate on the four MT50 tasks where MetaWorld's scripted
# controllers (the teachers) are weakest at 150 steps. The envs are given
# clip(gate's action + 0.5 x the actor's action): the actor (4 experts of 2x256 and a language
# gate) learns a correction of the scripted controllers, starting from zero, so the first
# rollouts are the teachers' own plus exploration noise (std 0.2 before the tanh). Fine-tuning
# the distilled bundle instead (mt50-finetune-weakest.yaml) starts below the teachers (0.533 on
# these tasks) and stayed below them on 3 of 4. The critics learn alone for the first 3,000
# steps per task after the 1,500 of warm-up; the anchor keeps the correction small.
# Every option not set here has the default printed by `lexpol train --defaults sac`.
algorithm: sac
method: lexpol
benchmark: bin-picking-v3,disassemble-v3,push-back-v3,shelf-place-v3
encoder: all-MiniLM-L6-v2+words
residual_over: training/bundles/mt50-scripted-gate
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
out_dir: runs/mt50-residual-weakest
