# collsim: the two commands of the README.
#   make example   set up .venv, run the example grid sweep into results/example-grid, print its summary
#   make test      set up .venv, lint, and run the whole test suite (make test-fast: without the slow tier)
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

PEER   := .cache/capytaine_peer.json

.PHONY: setup example test test-fast lint peer clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

$(STAMP): $(BIN)/python pyproject.toml
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

setup: $(STAMP)

example: $(STAMP)
	rm -rf results/example-grid
	$(BIN)/collsim sweep scenarios/sweep_grid.toml --out results/example-grid

# capytaine (the 3-D panel-method peer of the strip theory) needs pandas < 3: its own environment
.venv-bem/.installed:
	$(PYTHON) -m venv .venv-bem
	.venv-bem/bin/python -m pip install --quiet --upgrade pip
	.venv-bem/bin/python -m pip install --quiet 'capytaine>=2.2' 'pandas<3'
	touch .venv-bem/.installed

$(PEER): $(STAMP) .venv-bem/.installed tools/peer_input.py tools/capytaine_peer.py
	mkdir -p .cache
	$(BIN)/python tools/peer_input.py .cache/peer_input.json
	.venv-bem/bin/python tools/capytaine_peer.py .cache/peer_input.json $(PEER)

peer: $(PEER)

lint: $(STAMP)
	$(BIN)/ruff check .

test: $(STAMP) $(PEER) lint
	$(BIN)/python -m pytest -q

# the edit–test loop: everything but the tests marked slow (Dask clusters, killed processes, notebooks,
# the benchmark smoke run, the capytaine peer), which `make test` and CI always include
test-fast: $(STAMP)
	$(BIN)/python -m pytest -q -m "not slow"

clean:
	rm -rf $(VENV) .venv-bem .cache results .pytest_cache
