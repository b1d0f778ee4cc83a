# MT10 distilled with fewer experts than tasks (k = 4): which tasks share experts? Otherwise as
# mt10-distilled.yaml (results in training/results/mt10-distilled-k4).
algorithm: distill
benchmark: MT10
num_experts: 4
rounds: 8
episodes_per_round: 10
updates_per_round: 1500
time_limit_min: 20.0
seed: 0
out_dir: runs/mt10-distilled-k4
