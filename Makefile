# scc-sph: every target sets itself up on a fresh machine with Python 3.11 and make.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
export NUMBA_CACHE_DIR := $(CURDIR)/$(VENV)/numba-cache

.PHONY: demo test reliability bench bench-compare bench-headline bench-peer bench-page docs clean verify verify-quick validate validate-quick validate-stored

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[test]'
	touch $(STAMP)

demo: $(STAMP)  ## run the default scene and say where its output is
	$(BIN)/scc-sph run validation/scenes/column_collapse.toml --out runs/demo
	@echo "output: runs/demo/particles.vtkhdf (open in ParaView), runs/demo/summary.json"
	@echo "report: runs/demo/report.md"

test: $(STAMP)  ## the test suite (fast: CI runs this)
	$(BIN)/python -m pytest -q

reliability: $(STAMP)  ## a small run killed 20 times at random moments and resumed, and the bad inputs: reports/reliability.md
	SCC_FAULT_KILLS=20 SCC_RELIABILITY_PAGE=reports/reliability.md $(BIN)/python -m pytest -q solver/tests/test_reliability.py

verify: $(STAMP)  ## verification cases at full resolution: pages under reports/verification/
	$(BIN)/python -m verification

verify-quick: $(STAMP)  ## verification cases at the CI (pytest) size, pages under runs/verification-quick/
	$(BIN)/python -m verification --quick --out runs/verification-quick

validate: $(STAMP)  ## validation cases (the paper's tables and figures) at full resolution, pages under reports/validation/
	$(BIN)/python -m validation

validate-quick: $(STAMP)  ## validation cases at the CI (pytest) size, pages under runs/validation-quick/
	$(BIN)/python -m validation --quick --out runs/validation-quick

validate-stored: $(STAMP)  ## the full-resolution validation pages from the runs stored so far, running none (partial pages say what they lack)
	$(BIN)/python -m validation --stored

# the saved run's name: benchmarks/results/<machine>/NNNN_<name>.json
BENCH_SAVE ?= step

bench: $(STAMP)  ## per-step benchmark, saved under benchmarks/results/; then the page reports/benchmarks/index.md
	$(BIN)/python -m pytest benchmarks -q --benchmark-only \
	  --benchmark-storage=file://benchmarks/results --benchmark-save=$(BENCH_SAVE)
	$(BIN)/python -m benchmarks.page

bench-compare: $(STAMP)  ## the per-step benchmarks again, against the latest saved step run: fails where a mean is over 10 % slower
	@last=$$(ls benchmarks/results/*/*_step.json 2>/dev/null | sort | tail -n 1); \
	if [ -z "$$last" ]; then echo "bench-compare: no saved step run under benchmarks/results/: run make bench first"; exit 2; fi; \
	echo "bench-compare: against $$last"; \
	$(BIN)/python -m pytest benchmarks -q --benchmark-only --benchmark-storage=file://benchmarks/results \
	  --benchmark-compare=$$(basename $$last | cut -c1-4) --benchmark-compare-fail=mean:10% --benchmark-save=step

HEADLINE ?=  # one headline run by name (HEADLINE=mix1_paper_run); empty: all of them

bench-headline: $(STAMP)  ## whole Mix 1 slump runs at the paper's resolution, timed (hours; resumes), JSON under benchmarks/results/
	SCC_HEADLINE=1 $(BIN)/python -m pytest benchmarks/test_headline.py -q --benchmark-only $(if $(HEADLINE),-k '$(HEADLINE)') \
	  --benchmark-storage=file://benchmarks/results --benchmark-save=headline
	$(BIN)/python -m benchmarks.page

bench-peer: $(STAMP)  ## the dam break in scc-sph and in PySPH side by side (installs PySPH from source, minutes), JSON under benchmarks/results/
	$(BIN)/pip install --quiet -e '.[test,peer]'
	SCC_PEER=1 $(BIN)/python -m pytest benchmarks/test_peer.py -q -s --benchmark-only \
	  --benchmark-storage=file://benchmarks/results --benchmark-save=peer
	$(BIN)/python -m benchmarks.page

bench-page: $(STAMP)  ## reports/benchmarks/index.md from the saved runs, nothing run
	$(BIN)/python -m benchmarks.page

docs: $(STAMP)  ## regenerate the scene-key reference from its one source
	$(BIN)/scc-sph keys > docs/scene-keys.md

clean:
	rm -rf runs .pytest_cache
