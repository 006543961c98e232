# Both targets create or refresh the virtual environment themselves.
# Python comes from .python-version (3.12) through pyenv, or from $(PYTHON).
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: run test test-fast bench clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	$(PY) -m cobot_drake.pomdp.compiled  # the kernels compiled while setting up, not inside the first run
	touch $(STAMP)

run: $(STAMP)
	$(PY) run_scenario.py $(ARGS)

# The tests start about a hundred Python processes: each reads the package's bytecode from
# __pycache__ instead of compiling it again, even where the environment sets PYTHONDONTWRITEBYTECODE.
# One process by default: the suite's own CPU cost. JOBS=2 runs two xdist workers, about a third
# less wall time for about a sixth more CPU on 2 cores (docs/performance.md, "The test suite").
JOBS ?= 1
test: $(STAMP)
	PYTHONDONTWRITEBYTECODE= $(PY) -m pytest -q $(if $(filter-out 1,$(JOBS)),-n $(JOBS)) $(ARGS)

# the edit-test loop: the pure core's unit tests, without the slow ones (make test runs everything),
# on two workers: here the wait is what counts
test-fast: $(STAMP)
	PYTHONDONTWRITEBYTECODE= $(PY) -m pytest -q -n 2 -m "not slow" tests/collab tests/pomdp tests/test_stats.py tests/test_scenario.py $(ARGS)

bench: $(STAMP)
	$(PY) benchmarks/bench_planners.py $(ARGS)

clean:
	rm -rf $(VENV) build *.egg-info
