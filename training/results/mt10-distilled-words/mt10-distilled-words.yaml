# The committed bundle training/bundles/mt10-distilled/: MetaWorld's ten MT10 scripted controllers
# distilled by DAgger into a LEXPOL actor (one expert per task, language gate). Every option not
# set here has the default printed by `lexpol distill --defaults`. The L1 action loss copies the
# controllers' phase switches (peg-insert-side) where MSE averages across them.
algorithm: distill
benchmark: MT10
loss: l1
rounds: 8
episodes_per_round: 10
updates_per_round: 1500
time_limit_min: 20.0
seed: 0
out_dir: runs/mt10-distilled-words
encoder: all-MiniLM-L6-v2+words
