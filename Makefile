# Two front-door commands: `make demo` (the main job) and `make test` (the test suite).
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test browser mutation lint clean-venv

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

# The suite runs on two workers (pytest-xdist) in a random order (pytest-randomly; the seed is
# printed: rerun one order with TEST_ARGS=--randomly-seed=N).
TEST_ARGS ?=
test: $(STAMP)
	OPENBLAS_NUM_THREADS=1 $(BIN)/python -m pytest -q -n 2 $(TEST_ARGS)

# Set-up for the page test (tests/test_study.py, marker browser): Debian's chromium, installed
# with apt-get when missing and when run as root; without it the test is skipped with the reason.
browser:
	@if command -v chromium >/dev/null || command -v chromium-browser >/dev/null; then \
		echo "chromium: $$(command -v chromium || command -v chromium-browser)"; \
	elif command -v apt-get >/dev/null && [ "$$(id -u)" = 0 ]; then \
		DEBIAN_FRONTEND=noninteractive apt-get update -qq && \
		DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium; \
	else \
		echo "chromium is absent and cannot be installed here (needs root apt-get):" \
		     "the browser test will be skipped"; \
	fi

# Mutation testing (mutmut, in place, one module at a time with only the tests that cover it,
# on the functions scripts/mutation.py selects in large modules; docs/testing.md has the
# scores). MUTATE=<module> runs one target (`python scripts/mutation.py --list`).
mutation: $(STAMP)
	$(BIN)/pip install --quiet "mutmut[patch]>=2.4,<3"
	$(BIN)/python scripts/mutation.py $(if $(MUTATE),--module $(MUTATE))

lint: $(STAMP)
	$(BIN)/ruff check harness stats tests scripts

clean-venv:
	rm -rf $(VENV)
