# Two entry points on a fresh machine with Python 3.11+ (each sets up .venv itself):
#   make run    generate the URDF and run the closed-loop checks
#   make test   lint, format check and the whole test suite
# and, once set up:
#   make quick  the tests without the slow and the browser ones (26 s of CPU, 2026-12-25)
#   make dev    an editable install with the test tools, for working on the code
#   make docs   regenerate docs/img and docs/measured.md (scripts/make_docs.py, minutes)
PY ?= python3
JOBS ?= 2
VENV ?= .venv
BIN := $(VENV)/bin
RUN_STAMP := $(VENV)/.dpra-run
TEST_STAMP := $(VENV)/.dpra-test
SOURCES := pyproject.toml $(shell find dpra_pin description -name '*.py' -o -name '*.yaml' -o -name '*.xacro' -o -name '*.srdf')
PIP := $(BIN)/python -m pip install --disable-pip-version-check --progress-bar off

.PHONY: run test quick lint bench docs dev clean

$(BIN)/python:
	@echo "make: creating the virtual environment $(VENV)"
	$(PY) -m venv $(VENV)

$(RUN_STAMP): $(SOURCES) | $(BIN)/python
	@echo "make: installing dpra_pin and what it needs to run (pin, xacro, yourdfpy, meshcat, ...)"
	$(PIP) .
	touch $(RUN_STAMP)

$(TEST_STAMP): $(SOURCES) | $(BIN)/python
	@echo "make: installing dpra_pin with its test tools (pytest, ruff, hypothesis, mujoco, ...)"
	$(PIP) ".[test]"
	touch $(TEST_STAMP) $(RUN_STAMP)

run: $(RUN_STAMP)
	$(BIN)/dpra urdf -o out/dpra.urdf
	$(BIN)/dpra check

lint: $(TEST_STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

# make test: the suite on $(JOBS) processes (pytest-xdist, each file on one worker so that
# its module fixtures are built once; the files with the most slow tests handed out first,
# tests/conftest.py), then the timing-sensitive tests (signals, killed Dask processes:
# marked serial) after it, by themselves, their files on $(JOBS) processes too; plain
# `pytest` runs everything in one process.
test: lint
	$(BIN)/pytest -n $(JOBS) --dist loadfile --no-loadscope-reorder -m "not serial"
	$(BIN)/pytest -n $(JOBS) --dist loadfile --no-loadscope-reorder -m serial

quick: $(TEST_STAMP)
	$(BIN)/pytest -m "not slow and not browser"

bench: $(RUN_STAMP)
	$(BIN)/dpra bench

docs: $(RUN_STAMP)
	$(BIN)/python scripts/make_docs.py

dev: | $(BIN)/python
	$(PIP) -e ".[test]"

clean:
	rm -rf $(VENV) out build *.egg-info
