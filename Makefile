# Two front-door commands: `make demo` (the main job) and `make test` (the test suite).
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test lint clean-venv

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip

$(STAMP): pyproject.toml | $(BIN)/python
	$(BIN)/pip install --quiet -e '.[test,dask]'
	touch $(STAMP)

# The main job: the paper case end to end (campaign, statistics, risk, factor combinations,
# safety windows, icing display, report). Sized to finish in about ten minutes on 2 cores;
# DEMO_ARGS="--runs 3000 --factor-runs 3000" reproduces the paper's campaign size.
DEMO_OUT ?= out/demo
DEMO_ARGS ?= --runs 200 --factor-runs 30

demo: $(STAMP)
	$(BIN)/icerisk trim --altitude-m 3000 --speed-mps 120
	$(BIN)/icerisk study paper-case $(DEMO_ARGS) --out $(DEMO_OUT)

test: $(STAMP)
	OPENBLAS_NUM_THREADS=1 $(BIN)/python -m pytest -q

lint: $(STAMP)
	$(BIN)/ruff check harness stats tests scripts

clean-venv:
	rm -rf $(VENV)
