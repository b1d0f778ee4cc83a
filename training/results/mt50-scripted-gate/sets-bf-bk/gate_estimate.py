"""Would the gate gain from the resolver's second opinion? A rollout-free estimate (as
``../catalogue-1.7-tried/routing_estimate.py``: each line scores the success, in
expert_by_task.csv, of the expert it is routed to on its own task, over the same for the canonical
descriptions): the committed gate's own routing, and its class routing (each task class to its
expert) driven by the resolver's task, MiniLM alone and with mpnet's second opinion
(``python .../gate_estimate.py SET ...``; ROS env sourced). For choosing what to build, never a
reported success."""

from __future__ import annotations

import sys

import numpy as np

from lexpol.bundle import load_bundle, read_manifest
from lexpol.catalogue import load_catalogue, task_texts
from lexpol.encoder import TextEncoder
from lexpol.routing import read_matrix, route_texts
from lexpol.serving import ContextResolver, classifier_encoders

BUNDLE = "training/bundles/mt50-scripted-gate"
MATRIX = "training/results/mt50-scripted-gate/expert_by_task.csv"


def main() -> None:
    policy = load_bundle(BUNDLE)
    catalogue = load_catalogue()
    classes = read_manifest(BUNDLE)["gate"]["classes"]
    success = dict(zip(policy.tasks, read_matrix(MATRIX, policy.tasks, policy.expert_names),
                       strict=True))
    encoder = TextEncoder(policy.encoder_id)
    resolvers = {
        "MiniLM alone": ContextResolver(encoder, "MT50"),
        "second opinion": ContextResolver(encoder, "MT50", classifier_encoders=[
            TextEncoder(e) for e in classifier_encoders("MT50")]),
    }

    def estimate(lines: list[tuple[str, str]]) -> dict[str, float]:
        weights = route_texts(policy, encoder, [x for _, x in lines])
        out = {"the gate": float(np.mean([w @ success[t] for w, (t, _) in
                                          zip(weights, lines, strict=True)]))}
        for name, resolver in resolvers.items():
            out[name] = float(np.mean([
                success[t][classes[policy.tasks.index(resolver.resolve(x).task)]]
                for t, x in lines]))
        return out

    canonical = estimate([(t, catalogue.task(t).description) for t in policy.tasks])
    print("canonical " + ", ".join(f"{k} {v:.3f}" for k, v in canonical.items()))
    for s in sys.argv[1:]:
        got = estimate(task_texts(s, policy.tasks))
        print(f"{s}: " + ", ".join(f"{k} {v / canonical[k]:.3f}" for k, v in got.items()),
              flush=True)


if __name__ == "__main__":
    main()
