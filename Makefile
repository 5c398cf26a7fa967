# Two entry points on a fresh machine with Python 3.11+ (each sets up .venv itself):
#   make run    generate the URDF and run the closed-loop checks
#   make test   lint, format check and the test suite
PY ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.dpra-installed
SOURCES := pyproject.toml $(shell find dpra_pin description -name '*.py' -o -name '*.yaml' -o -name '*.xacro')

.PHONY: run test lint bench clean

$(STAMP): $(SOURCES)
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q ".[test]"
	touch $(STAMP)

run: $(STAMP)
	mkdir -p out
	$(BIN)/dpra urdf -o out/dpra.urdf
	$(BIN)/dpra check

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

test: lint
	$(BIN)/pytest

bench: $(STAMP)
	$(BIN)/dpra bench

clean:
	rm -rf $(VENV) out build *.egg-info
