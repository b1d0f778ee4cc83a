# lexpol: the README's commands. Every target sets itself up first (scripts/setup.sh is idempotent).
SHELL := /bin/bash
PY := .venv/bin/python
# The ROS 2 environment (venv, built workspace, localhost-only DDS) for targets that need it.
ROS := source scripts/ros_env.sh &&
export MUJOCO_GL ?= egl
export LEXPOL_CACHE ?= $(CURDIR)/.cache/lexpol

.PHONY: setup demo test lint mt10-gate mt50-gate mt50-gate-minilm-mpnet mt10-distilled mt50-distilled mt50-residual mt10-100k bf16-check repro bench bench-graph bench-recorder bench-storm bench-resolver clean

setup:
	bash scripts/setup.sh

## Main job: the ROS 2 graph with the committed MT10 bundle, ten instructions, one episode each.
demo: setup
	$(ROS) lexpol demo $(if $(BUNDLE),--bundle $(BUNDLE))

## Default test suite (CI): lint plus every test not marked slow, on two workers (pytest-xdist;
## each its own DDS domain and one compute thread). setup warms the caches a graph start reads.
test: setup
	.venv/bin/ruff check .
	$(ROS) python -m pytest -q -n 2 -m "not slow" tests

lint: setup
	.venv/bin/ruff check .

## Main job: train the language gate over MT10's frozen scripted experts and write the bundle.
mt10-gate: setup
	.venv/bin/lexpol train training/lexpol/configs/mt10-scripted-gate.yaml --bundle training/bundles/mt10-scripted-gate
	.venv/bin/lexpol eval training/bundles/mt10-scripted-gate --seeds 100 101 102 --heldout --routing --report training/bundles/mt10-scripted-gate/report.json

## The language gate over MT50's 50 frozen scripted controllers, its bundle and its report
## (the expert-by-task matrix included).
mt50-gate: setup
	.venv/bin/lexpol train training/lexpol/configs/mt50-scripted-gate.yaml --bundle training/bundles/mt50-scripted-gate
	.venv/bin/lexpol eval training/bundles/mt50-scripted-gate --seeds 100 --ceiling --heldout --routing --matrix training/results/mt50-scripted-gate/expert_by_task.csv --gate-plot training/results/mt50-scripted-gate/gate.png --report training/bundles/mt50-scripted-gate/report.json

## The same gate reading MiniLM's and all-mpnet-base-v2's features (a joint encoder), refit on
## the bandit statistics mt50-gate committed (no rollouts), and its report.
mt50-gate-minilm-mpnet: setup
	$(PY) scripts/refit_gate.py training/lexpol/configs/mt50-scripted-gate-minilm-mpnet.yaml training/results/mt50-scripted-gate/bandit.csv --bundle training/bundles/mt50-scripted-gate-minilm-mpnet
	.venv/bin/lexpol eval training/bundles/mt50-scripted-gate-minilm-mpnet --seeds 100 --heldout --report training/bundles/mt50-scripted-gate-minilm-mpnet/report.json

## The scripted controllers distilled by DAgger into a LEXPOL network (experts + gate), bundled.
mt10-distilled: setup
	.venv/bin/lexpol distill training/lexpol/configs/mt10-distilled.yaml --bundle training/bundles/mt10-distilled
	.venv/bin/lexpol eval training/bundles/mt10-distilled --seeds 100 101 102 --heldout --gate-plot training/results/mt10-distilled/gate.png --report training/results/mt10-distilled/report.json

mt50-distilled: setup
	.venv/bin/lexpol distill training/lexpol/configs/mt50-distilled.yaml --bundle training/bundles/mt50-distilled
	.venv/bin/lexpol eval training/bundles/mt50-distilled --seeds 100 101 102 --gate-plot training/results/mt50-distilled/gate.png --report training/results/mt50-distilled/report.json

## Residual SAC on the four MT50 tasks with the weakest teachers, over the MT50 scripted gate (~80
## min on one thread) and over each task's own controller (~60 min), each with before/after on
## unseen env seeds.
MT50_WEAKEST := bin-picking-v3,disassemble-v3,push-back-v3,shelf-place-v3
mt50-residual: setup
	.venv/bin/lexpol train training/lexpol/configs/mt50-residual-weakest.yaml --threads 1 --bundle training/bundles/mt50-residual-weakest
	.venv/bin/lexpol eval training/bundles/mt50-residual-weakest/base --benchmark $(MT50_WEAKEST) --seeds 100 101 102 103 104 --episodes 10 --ceiling --report training/results/mt50-residual-weakest/eval-teacher-and-gate.json
	.venv/bin/lexpol eval training/bundles/mt50-residual-weakest --benchmark $(MT50_WEAKEST) --seeds 100 101 102 103 104 --episodes 10 --report training/results/mt50-residual-weakest/eval-after.json
	.venv/bin/lexpol train training/lexpol/configs/mt50-own-weakest.yaml --bundle training/bundles/mt50-own-weakest
	cp runs/mt50-own-weakest/bandit.csv runs/mt50-own-weakest/curve.csv runs/mt50-own-weakest/curve.png runs/mt50-own-weakest/summary.json training/results/mt50-own-weakest/
	.venv/bin/lexpol train training/lexpol/configs/mt50-residual-own-weakest.yaml --threads 1
	cp runs/mt50-residual-own-weakest/curve.csv runs/mt50-residual-own-weakest/curve.png runs/mt50-residual-own-weakest/summary.json training/results/mt50-residual-own-weakest/
	.venv/bin/lexpol eval runs/mt50-residual-own-weakest/bundle/base --benchmark $(MT50_WEAKEST) --seeds 100 101 102 103 104 --episodes 10 --ceiling --report training/results/mt50-residual-own-weakest/eval-teacher.json
	.venv/bin/lexpol eval runs/mt50-residual-own-weakest/bundle --benchmark $(MT50_WEAKEST) --seeds 100 101 102 103 104 --episodes 10 --report training/results/mt50-residual-own-weakest/eval-after.json

## The paper's MT10 100k comparison: every method and seed, resumable (days of CPU). Runs live in
## $$LEXPOL_RUNS (else runs/); each completed run's small files go to training/results/mt10-100k.
mt10-100k: setup
	.venv/bin/lexpol experiment training/lexpol/configs/mt10-100k.yaml

bf16-check: setup
	.venv/bin/python scripts/check_bf16.py training/lexpol/configs/mt10-100k.yaml --seeds 0 1 --steps 20000 --bf16-runs training/results/mt10-100k

## Re-run the cheap headline results from scratch; one line each: reproduced or differs (~25 min).
repro: setup
	$(PY) scripts/repro.py --out training/results/repro.txt

bench: setup
	$(PY) scripts/bench_core.py

bench-graph: setup
	$(ROS) python scripts/bench_graph.py --executors fast single --pairs 3

## The MT50 task classifier's second encoder: resolver start and per-text time, alone and with it.
bench-resolver: setup
	$(ROS) python scripts/bench_resolver.py

## Task strings at 20 Hz (half of them bad) for 45 s through the graph: actions/s before and during.
bench-storm: setup
	$(ROS) python scripts/bench_storm.py

clean:
	rm -rf runs .pytest_cache .ruff_cache

bench-recorder: setup
	$(ROS) python scripts/bench_recorder.py
