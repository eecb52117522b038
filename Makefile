# mwt developer contract. `make help` lists the targets.
PY       ?= python3.11
VENV     := .venv
BIN      := $(VENV)/bin
STAMP    := $(VENV)/.installed
export CARGO_TERM_COLOR ?= never

.DEFAULT_GOAL := help
.PHONY: help setup build demo test test-full lint fmt bench clean \
	reproduce-dorzan2012 reproduce-qin1997 reproduce-smoke

help: ## list the targets
	@grep -E '^[a-zA-Z0-9_-]+:.*## ' $(MAKEFILE_LIST) | awk -F':.*## ' '{printf "  make %-22s %s\n", $$1, $$2}'

$(STAMP): pyproject.toml constraints.txt
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --disable-pip-version-check -c constraints.txt maturin
	# Develop (editable) install with the test extras; PIP_CONSTRAINT makes the
	# dependency install use the versions the tests passed on.
	PIP_CONSTRAINT=$(CURDIR)/constraints.txt PIP_DISABLE_PIP_VERSION_CHECK=1 \
		$(BIN)/maturin develop --release --extras test --quiet
	touch $(STAMP)

setup: $(STAMP) build ## create .venv, install mwt (editable) with test extras, build the Rust extension

build: $(STAMP) ## (re)build the Rust extension into mwt/_core (release)
	$(BIN)/maturin develop --release --skip-install --quiet
	$(BIN)/python -c "import mwt._core"

demo: setup ## run the main job on an embedded default (writes demo-out/)
	$(BIN)/python -m mwt.demo --out demo-out

test: setup ## cargo test + pytest (slow tests excluded)
	cargo test --release --quiet -p mwt-core
	$(BIN)/python -m pytest -q

test-full: setup ## all tests, the slow ones included
	cargo test --release --quiet -p mwt-core -- --include-ignored
	$(BIN)/python -m pytest -q -m ""

lint: setup ## ruff, cargo fmt --check, cargo clippy -D warnings
	$(BIN)/ruff check mwt tests benches
	$(BIN)/ruff format --check mwt tests benches
	cargo fmt --all -- --check
	cargo clippy --all-targets --release -- -D warnings

fmt: setup ## format Rust and Python sources
	cargo fmt --all
	$(BIN)/ruff format mwt tests benches
	$(BIN)/ruff check --fix mwt tests benches

bench: setup ## benchmarks; writes bench-out/results.md
	$(BIN)/python -m benches.run --out bench-out

JOBS ?= 2
# The e-sweep comparison set: instances and seeds that every e value has.
ELIT_SET := seed < 10 and instance_id in ['LD40-1', 'LD40-2', 'LD80-1', 'LD80-2']
reproduce-dorzan2012: setup ## the ACO paper's campaign (5,760 runs + e sweep + Euclidean; resumable) + reports/dorzan2012*/
	$(BIN)/mwt run +experiment=dorzan2012 -m hydra/launcher=local runner.shards=$(JOBS)
	$(BIN)/mwt run +experiment=dorzan2012_elitist -m hydra/launcher=local runner.shards=$(JOBS)
	$(BIN)/mwt run +experiment=dorzan2012_euclidean -m hydra/launcher=local runner.shards=$(JOBS)
	$(BIN)/mwt report dorzan2012 --where "elitist_weight == 1"
	for e in 1 5 25 100; do \
	  $(BIN)/mwt report dorzan2012 --where "(elitist == False or elitist_weight == $$e) and $(ELIT_SET)" --label e=$$e || exit 1; \
	done
	$(BIN)/mwt report dorzan2012_euclidean

reproduce-qin1997: setup ## the GA paper's sweeps (resumable) + reports/qin1997/
	$(BIN)/mwt run +experiment=qin1997 -m hydra/launcher=local runner.shards=$(JOBS)
	$(BIN)/mwt report qin1997

reproduce-smoke: setup ## both papers' smoke studies (paper-length runs, under a minute) + their reports
	$(BIN)/mwt run +experiment=dorzan2012_smoke -m hydra/launcher=local runner.shards=$(JOBS)
	$(BIN)/mwt report dorzan2012_smoke
	$(BIN)/mwt run +experiment=qin1997_smoke -m hydra/launcher=local runner.shards=$(JOBS)
	$(BIN)/mwt report qin1997_smoke

clean: ## remove build artefacts and the venv
	cargo clean
	rm -rf $(VENV) demo-out bench-out .pytest_cache .ruff_cache mwt/_core*.so
