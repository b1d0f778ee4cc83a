# SAC fine-tuning of the distilled MT50 bundle on the four MT50 tasks where MetaWorld's scripted
# controllers (its teachers) are weakest at 150 steps. The actor starts as the bundle's (50
# experts of 2x256 and its gate); the critics learn alone for the first 5,000 steps per task.
# Every option not set here has the default printed by `lexpol train --defaults sac`.
algorithm: sac
method: lexpol
benchmark: bin-picking-v3,disassemble-v3,push-back-v3,shelf-place-v3
init_from: training/bundles/mt50-distilled
init_steps: 1500
actor_delay: 5000
total_steps: 50000
eval_every: 5000
eval_episodes: 10
bf16: true
seed: 0
out_dir: runs/mt50-finetune-weakest
