# The base of mt50-residual-own-weakest.yaml: a language gate over the scripted controllers of the
# four MT50 tasks where they are weakest at 150 steps, learned by the per-task UCB bandit. Each
# task's own controller is the only one of the four that solves it, so the gate routes each task
# to its own controller: the teacher itself, as a bundle a residual can be trained over.
# Every option not set here has the default printed by `lexpol train --defaults gate`.
algorithm: gate
benchmark: bin-picking-v3,disassemble-v3,push-back-v3,shelf-place-v3
encoder: all-MiniLM-L6-v2+words
experts: scripted
exploration: ucb
paraphrases: true
episodes_per_task: 20
eval_every: 20
eval_episodes: 10
seed: 0
out_dir: runs/mt50-own-weakest
