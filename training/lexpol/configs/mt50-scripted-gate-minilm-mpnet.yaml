# The committed bundle training/bundles/mt50-scripted-gate-minilm-mpnet/: the gate of
# mt50-scripted-gate.yaml (the same bandit statistics and experts) reading two frozen encoders.
# Its context joins MiniLM's features and all-mpnet-base-v2's, and the linear task classifier
# fits each encoder's block apart and adds mpnet's logits at half weight, as the context node's
# resolver does with its second opinion (docs/results/mt50-scripted-gate.md). Refit, no rollouts:
#   python scripts/refit_gate.py training/lexpol/configs/mt50-scripted-gate-minilm-mpnet.yaml \
#       training/results/mt50-scripted-gate/bandit.csv \
#       --bundle training/bundles/mt50-scripted-gate-minilm-mpnet
algorithm: gate
benchmark: MT50
# the goal phrasing (less the start state a text names), as sentence plus content-word features
# of two frozen encoders: mpnet's classifier is a second opinion at half weight
encoder: all-MiniLM-L6-v2+goal+words|all-mpnet-base-v2+goal+words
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
out_dir: runs/mt50-scripted-gate-minilm-mpnet
