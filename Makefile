# balldem: set-up and run commands.  Each target bootstraps .venv on first use.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-stamp
SPHINXOPTS ?= -W --keep-going  # make docs SPHINXOPTS= builds whatever the warnings

.PHONY: demo chapter8 test test-slow bench docs clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

demo: $(STAMP)  ## the main job: the 124-disc biaxial test of thesis 8.3, curve, pictures and report in out/example
	$(BIN)/balldem reproduce example --out out/example $(DEMO_OPTS)

chapter8: $(STAMP)  ## every test of thesis chapter 8 with its report, in out/chapter8
	$(BIN)/balldem reproduce chapter8 --out out/chapter8

test: $(STAMP)  ## the default test suite (what CI runs)
	$(BIN)/python -m pytest -q

test-slow: $(STAMP)  ## the long physics runs, marked slow
	$(BIN)/python -m pytest -q -m slow

bench: $(STAMP)  ## benchmarks: the engine (disc-steps/s), a moving scene, the periodic cell, spheres; tables and JSON in out/
	mkdir -p out
	$(BIN)/python benchmarks/bench_engine.py --json out/bench.json
	$(BIN)/python benchmarks/bench_dynamic.py --json out/bench_dynamic.json
	$(BIN)/python benchmarks/bench_periodic.py --json out/bench_periodic.json
	$(BIN)/python benchmarks/bench_spheres.py --json out/bench_spheres.json

docs: $(STAMP)  ## the API reference (from the docstrings) and the guides as HTML, in out/docs; warnings are errors
	$(BIN)/sphinx-build $(SPHINXOPTS) -q -b html -c docs/api docs out/docs
	@echo "out/docs/api/index.html"

clean:
	rm -rf out .pytest_cache
