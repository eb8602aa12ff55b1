# vimiqp: every target that needs the environment depends on `install`,
# so `make plan` and `make test` work as the first command on a fresh clone.
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed

.PHONY: install plan test lint scenarios regression-update bench roadmap-bench clean

install: $(STAMP)

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[dev]'
	touch $(STAMP)

plan: install
	$(BIN)/vimiqp plan scenarios/peg.yaml

test: install
	$(BIN)/pytest -q

lint: install
	$(BIN)/ruff check vimiqp tests benchmarks
	$(BIN)/mypy vimiqp

scenarios: install
	$(BIN)/vimiqp batch scenarios/*.yaml

regression-update: install
	$(BIN)/python -m tests.regression.update_baseline

bench: install
	$(BIN)/vimiqp bench

roadmap-bench: install
	$(BIN)/python benchmarks/roadmap_bench.py

clean:
	rm -rf $(VENV) outputs/*/ .pytest_cache .mypy_cache .ruff_cache
