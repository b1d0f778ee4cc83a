"""An estimate of a gate's held-out success without rollouts, used to choose, never reported as a
success: each line scores the gate-weighted success of the experts on its own task in
expert_by_task.csv, over the same for the canonical descriptions (lexpol.routing.routing_report's
routed_success is the same with all weight on the top expert: 0.957 against 0.956 on Q). On N-Q
it came within 0.004 of `lexpol eval` for the committed gate (0.993/0.965/0.961/0.909 against
0.994/0.966/0.961/0.913).
From the repo root with the ROS env sourced:

    python training/results/mt50-scripted-gate/catalogue-1.7-tried/routing_estimate.py \\
        BUNDLE training/lexpol/data/heldout_mt50_q.tsv ...
"""

import sys

import numpy as np

from lexpol.bundle import load_bundle
from lexpol.catalogue import load_catalogue, read_task_texts
from lexpol.encoder import TextEncoder
from lexpol.routing import read_matrix, route_texts

MATRIX = "training/results/mt50-scripted-gate/expert_by_task.csv"


def main() -> None:
    policy = load_bundle(sys.argv[1])
    catalogue = load_catalogue()
    success = dict(zip(policy.tasks, read_matrix(MATRIX, policy.tasks, policy.expert_names),
                       strict=True))
    encoder = TextEncoder(policy.encoder_id)

    def estimate(pairs: list[tuple[str, str]]) -> np.ndarray:
        weights = route_texts(policy, encoder, [x for _, x in pairs])
        return np.array([w @ success[t] for w, (t, _) in zip(weights, pairs, strict=True)])

    canonical = estimate([(t, catalogue.task(t).description) for t in policy.tasks]).mean()
    print(f"canonical estimate {canonical:.3f}")
    for path in sys.argv[2:]:
        score = estimate(read_task_texts(path, policy.tasks))
        print(f"{path}: estimate {score.mean():.3f} = {score.mean() / canonical:.3f} of canonical;"
              f" lines below 0.2: {(score < 0.2).sum()}")


if __name__ == "__main__":
    main()
