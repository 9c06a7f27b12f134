# Two commands: `make verify` (the whole job) and `make test` (the tests).
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
# pytest-xdist workers for `make test` (one file per worker, so a module's fixture is built once, in conftest.py's
# order: the long files first); 0 runs serially
TEST_WORKERS ?= 2
# reinstall whenever pyproject.toml changes
STAMP  := $(VENV)/.installed-$(shell cat pyproject.toml 2>/dev/null | cksum | cut -d' ' -f1)

.PHONY: verify test test-fast bench atlas faults install clean

install: $(STAMP)

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet -e '.[test]'
	rm -f $(VENV)/.installed-*
	touch $@

## make verify: the coarse claim atlas (5x5 cells of the cheapest general claims, reports/atlas-coarse.json; its failure
## does not stop the run), then every claim: reports/results.json, the figures and reports/proof-check.pdf
verify: $(STAMP)
	-$(PY) -m verify atlas --coarse --json reports/atlas-coarse.json
	$(PY) -m verify --install-tex $(ARGS)

## make test: ruff (pyproject's [tool.ruff]), then the test suite, including a quick end-to-end pipeline (pytest's "no tests" exit 5 fails)
test: $(STAMP)
	$(PY) -m ruff check verify derivations tests
	@$(PY) -m pytest -n $(TEST_WORKERS) --dist loadfile --no-loadscope-reorder $(PYTEST_ARGS); rc=$$?; \
	if [ $$rc -eq 5 ]; then echo "make test: pytest collected no tests -- failing"; exit 1; fi; exit $$rc

test-fast: $(STAMP)
	$(MAKE) test PYTEST_ARGS="-m 'not slow'"

## make atlas: the claim atlas (every general claim over a 10x10 (rho_v, rho_d) grid, dask.distributed) -> reports/atlas.json,
## its maps in reports/figures; the next report shows it. ARGS passes options (for example ARGS="--scheduler tcp://host:8786")
atlas: $(STAMP)
	$(PY) -m verify atlas $(ARGS)

## make faults: the fault-injection harness (verify/core/faults.py, the paper's front verify/paper/faults.py): every fault of verify/paper/fault_catalogue.py applied to a
## copy of the tree, the quick pipeline run on it -> reports/faults.json (detection rate per module, the survivors and
## why). ARGS passes options (for example ARGS="--only prover-accepts-negative" or ARGS="--full")
faults: $(STAMP)
	$(PY) -m verify.paper.faults $(ARGS)

## make bench: reports/bench.json (each fast path against a plain baseline, measured in one run)
bench: $(STAMP)
	$(PY) -m verify.paper.bench

clean:
	rm -rf .cache reports/build reports/figures reports/results.json reports/atlas.json reports/atlas-coarse.json reports/bench.json reports/faults.json reports/proof-check.tex reports/proof-check.pdf reports/*.lock
