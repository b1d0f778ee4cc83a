# SAC fine-tuning of the distilled MT50 bundle on the four MT50 tasks where MetaWorld's scripted
# controllers (its teachers) are weakest at 150 steps. The actor starts as the bundle's (50
# experts of 2x256 and its gate); the critics learn alone for the first 5,000 steps per task.
# With SAC's defaults (actor_lr 3e-4, temperature 1.0: training/results/mt50-finetune-weakest/
# default-recipe) the actor collapsed from 0.525 to 0.0 within 5,000 actor steps per task; with
# the actor 10x slower and the temperature from 0.01 (slow-actor) within 1,000. So the actor's
# loss also holds it near the bundle's own actions (anchor_weight, TD3+BC's 2.5 as 0.4).
# Every option not set here has the default printed by `lexpol train --defaults sac`.
algorithm: sac
method: lexpol
benchmark: bin-picking-v3,disassemble-v3,push-back-v3,shelf-place-v3
init_from: training/bundles/mt50-distilled
init_steps: 1500
actor_delay: 5000
actor_lr: 3.0e-5
init_temperature: 0.01
anchor_weight: 0.4
total_steps: 15000
eval_every: 2500
eval_episodes: 10
bf16: true
seed: 0
out_dir: runs/mt50-finetune-weakest
