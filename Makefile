# Two commands on a fresh machine:  `make run`  and  `make test`.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: run test test-all venv clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[test]'
	touch $(STAMP)

venv: $(STAMP)

## the main job: set up (if needed) and run the paper's T8063 straight-path scenario
run: $(STAMP)
	$(BIN)/cranedyn run --out results

## lint, format check, type check and the default test suite (slow cases excluded); what CI runs
## (--dist loadscope: a test file runs on one worker, so its module fixtures and the kernels
##  it compiles are paid once per run, not once per worker: docs/performance.md)
test: $(STAMP)
	$(BIN)/ruff check src tests bench
	$(BIN)/ruff format --check src tests bench
	$(BIN)/mypy
	$(BIN)/python -m pytest -n 2 --dist loadscope -m "not slow" --durations=10

## everything, including the slow verification cases
test-all: $(STAMP)
	$(BIN)/python -m pytest -n 2 --dist loadscope

clean:
	rm -rf $(VENV) results .pytest_cache
