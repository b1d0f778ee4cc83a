# The committed bundle training/bundles/mt50-distilled/: MetaWorld's 50 MT50 scripted controllers
# distilled by DAgger into a LEXPOL actor (one expert per task, language gate), within an hour of
# a 2-core CPU. Every option not set here has the default printed by `lexpol distill --defaults`.
algorithm: distill
benchmark: MT50
rounds: 20
episodes_per_round: 10
updates_per_round: 1500
time_limit_min: 60.0
seed: 0
out_dir: runs/mt50-distilled
