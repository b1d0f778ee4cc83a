# lexpol: the README's commands. Every target sets itself up first (scripts/setup.sh is idempotent).
PY := .venv/bin/python
export MUJOCO_GL ?= egl
export LEXPOL_CACHE ?= $(CURDIR)/.cache/lexpol

.PHONY: setup test test-slow lint mt10-gate bench clean

setup:
	bash scripts/setup.sh

## Default test suite (CI): lint plus every test not marked slow.
test: setup
	.venv/bin/ruff check .
	$(PY) -m pytest -q -m "not slow" tests

## Opt-in long-budget tests.
test-slow: setup
	$(PY) -m pytest -q -m slow tests

lint: setup
	.venv/bin/ruff check .

## Main job: train the language gate over MT10's frozen scripted experts and write the bundle.
mt10-gate: setup
	.venv/bin/lexpol train training/lexpol/configs/mt10-scripted-gate.yaml --bundle training/bundles/mt10-scripted-gate
	.venv/bin/lexpol eval training/bundles/mt10-scripted-gate --seeds 100 101 102 --heldout --routing --report training/bundles/mt10-scripted-gate/report.json

bench: setup
	$(PY) scripts/bench_core.py

clean:
	rm -rf runs .pytest_cache .ruff_cache
