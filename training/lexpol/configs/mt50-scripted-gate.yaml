# The committed bundle training/bundles/mt50-scripted-gate/: a language gate learned by
# REINFORCE over MetaWorld's 50 frozen MT50 scripted controllers. Every option not set here has
# the default printed by `lexpol train --defaults gate`.
algorithm: gate
benchmark: MT50
experts: scripted
paraphrases: true
episodes_per_task: 300
eval_every: 50
seed: 0
time_limit_min: 45.0
out_dir: runs/mt50-scripted-gate
