# vimiqp: every target that needs the environment depends on `install`,
# so `make plan` and `make test` work as the first command on a fresh clone.
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed

.PHONY: install upgrade plan test test-fast lint scenarios scenarios-yumi simulate-suite regression-update roadmap-bench cto-bench bench bench-generated scenarios-generated-write clean

install: $(STAMP)

$(STAMP): pyproject.toml constraints.txt
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet --constraint constraints.txt -e '.[dev]'
	touch $(STAMP)

# Moves the pins: newest releases within pyproject.toml's ranges, then the regression is
# re-made and the diffs of constraints.txt and the baseline are shown for review.
upgrade: install
	$(BIN)/pip install --quiet --upgrade -e '.[dev]'
	{ sed -n '1,2p' constraints.txt; $(BIN)/pip freeze --exclude-editable; } > constraints.new
	mv constraints.new constraints.txt
	$(BIN)/python -m tests.regression.update_baseline
	git --no-pager diff --stat constraints.txt tests/regression/baseline.json
	git --no-pager diff constraints.txt

plan: install
	$(BIN)/vimiqp plan scenarios/peg.yaml

# Two pytest-xdist workers (the CI machine's two cores), one test file each at a time, so
# a file's module-scoped fixtures (the regression's six plans) run once.
TEST_WORKERS ?= 2
TEST_FLAGS   := -n $(TEST_WORKERS) --dist loadfile

test: install
	$(BIN)/pytest -q $(TEST_FLAGS)

# The tests not marked slow (@pytest.mark.slow: planning, MILP proofs, subprocesses,
# pictures, the regression): for a quick check while editing; CI runs `make test`.
test-fast: install
	$(BIN)/pytest -q $(TEST_FLAGS) -m "not slow"

lint: install
	$(BIN)/ruff check vimiqp tests benchmarks
	$(BIN)/mypy vimiqp

# Plans every scenario in parallel: outputs/NAME/plan.{json,png,gif}, outputs/summary.{json,csv}.
# Exits non-zero while any scenario is not solved and verified.
scenarios: install
	$(BIN)/vimiqp batch scenarios/*.yaml

# The six paper tasks with the ABB YuMi's finger limits (scenarios/yumi/, issue #15), seeds
# 0-4, 120 s each: outputs/yumi/. The table of docs/performance.md "Finger kinematics".
scenarios-yumi: install
	$(BIN)/vimiqp batch scenarios/yumi/*.yaml --seeds 0-4 --time-limit 120 --no-render --out outputs/yumi

# Plans every scenario (as `make scenarios`, no pictures) and executes each plan in MuJoCo:
# the table of docs/simulation.md, in outputs/simulation/suite.{md,json}. PLANS=DIR reuses
# a batch's plans (DIR/NAME/plan.json) instead of planning.
simulate-suite: install
	$(BIN)/python benchmarks/simulate_suite.py $(if $(PLANS),--plans $(PLANS))

# Re-plans every scenario and rewrites tests/regression/baseline.json (review the diff).
regression-update: install
	$(BIN)/python -m tests.regression.update_baseline

roadmap-bench: install
	$(BIN)/python benchmarks/roadmap_bench.py

cto-bench: install
	$(BIN)/python benchmarks/cto_bench.py

# The paper's experiments measured here: timing table, complexity (Fig. 9), ablations.
# Writes outputs/bench/results.{json,md} and complexity.png; about 7 minutes on 2 cores.
bench: install
	$(BIN)/vimiqp bench

# The generated suite (issue #17): every task of scenarios/generated/, seed 0, 60 s each, one
# worker; the table by class in outputs/suite-generated/results.{json,md}. JOBS=N for more.
bench-generated: install
	$(BIN)/vimiqp bench --suite generated -j $(or $(JOBS),1)

# Re-writes scenarios/generated/ from the generator (seed 0, 5 tasks per class); the test
# tests/suite/test_generated_files.py fails while the committed files differ from it.
scenarios-generated-write: install
	$(BIN)/python -m vimiqp.suite.generate --seed 0 --per-class 5 --out scenarios/generated

clean:
	rm -rf $(VENV) outputs/*/ .pytest_cache .mypy_cache .ruff_cache
