# The paper's MT50 100k-steps-per-task comparison (Table "MT50, 100k timesteps"): as mt10-100k,
# on the 50 tasks (CARE and LEXPOL+CARE get 10 state encoders on MT50 automatically). Its batch
# is 128 x 50 = 6400, five times MT10's: a GPU job (not run here).
name: mt50-100k
benchmark: MT50
methods: [lexpol, care, mtsac, lexpol_care, film, soft_modularization, amesac]
seeds: [0, 1]
seeds_per_method: {lexpol: [0, 1, 2]}
total_steps: 100000
sac:
  eval_every: 10000
  eval_episodes: 10
  checkpoint_every: 5000
  bf16: true
  compile: true  # ~1.2x faster updates (bench_core section 5); speed only, a run resumes either way
parallel: 1
out_dir: runs
