# The committed bundle training/bundles/mt10-scripted-gate/: a language gate learned by
# REINFORCE over MetaWorld's 10 frozen MT10 scripted controllers. Every option not set here has
# the default printed by `lexpol train --defaults gate`.
algorithm: gate
benchmark: MT10
experts: scripted
paraphrases: true
episodes_per_task: 400
eval_every: 50
seed: 0
time_limit_min: 30.0
out_dir: runs/mt10-scripted-gate
