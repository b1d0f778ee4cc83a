# MT50 distilled with fewer experts than tasks (k = 10): which of the 50 tasks share experts?
# Otherwise as mt50-distilled.yaml (k = 50), so the two differ in k only; results in
# training/results/mt50-distilled-k10.
algorithm: distill
benchmark: MT50
num_experts: 10
rounds: 20
episodes_per_round: 10
updates_per_round: 1500
time_limit_min: 60.0
seed: 0
out_dir: runs/mt50-distilled-k10
