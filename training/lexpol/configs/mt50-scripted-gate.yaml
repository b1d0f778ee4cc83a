# The committed bundle training/bundles/mt50-scripted-gate/: a language gate over MetaWorld's 50
# frozen MT50 scripted controllers, learned with a per-task UCB bandit choosing the experts and
# the gate fit to each task's best one (REINFORCE, the default, reaches 0.78 of the
# own-controller ceiling here; see docs/results/mt50-scripted-gate.md). Every option not set here
# has the default printed by `lexpol train --defaults gate`.
algorithm: gate
benchmark: MT50
# the goal phrasing (less the start state a text names), as sentence plus content-word features
# of the frozen encoder: held-out phrasings route better
encoder: all-MiniLM-L6-v2+goal+words
experts: scripted
exploration: ucb
# a linear gate fit as a penalised logistic regression, logits x30: held-out phrasings land on one
# solving controller more often than with the 2x50 MLP (see the gate_training module doc)
gate_hidden: []
fit: l2
# a task classifier, each task routed to its best expert (not one class per expert)
gate_classes: tasks
# the task classifier also fits the near-opposite pair texts, at the context node's weight: the
# direction a text asks for outweighs the objects the two tasks share
pair_text_weight: 0.25
paraphrases: true
episodes_per_task: 150
eval_every: 50
seed: 0
time_limit_min: 45.0
out_dir: runs/mt50-scripted-gate
