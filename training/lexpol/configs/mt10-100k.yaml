# The paper's MT10 100k-steps-per-task comparison (Table "MT10, 100k timesteps"): every method with
# the paper's appendix hyperparameters (SACConfig defaults), bf16 autocast on this CPU.
# `lexpol experiment training/lexpol/configs/mt10-100k.yaml` runs (or resumes) every run, in
# $LEXPOL_RUNS/mt10-100k (else runs/mt10-100k), and copies each completed run's small files into
# training/results/mt10-100k, whose table it rewrites.
name: mt10-100k
benchmark: MT10
methods: [lexpol, care, mtsac, lexpol_care, film, soft_modularization, amesac, single_sac]
seeds: [0, 1]
seeds_per_method: {lexpol: [0, 1, 2]}
total_steps: 100000
sac:
  eval_every: 10000
  eval_episodes: 10
  checkpoint_every: 5000
  bf16: true
  compile: true  # ~1.2x faster updates (bench_core section 5); speed only, a run resumes either way
# Two runs at once, one torch thread each: ~1.4x the steps per second of one run with both cores
# (measured in place on this 2-core machine: ~6.5 + ~7.5 vs ~10 step/task/s of LEXPOL; the update
# at batch 1280 does not use two threads well).
parallel: 2
results_dir: training/results/mt10-100k
