# Two commands: `make demo` and `make test`. Both create .venv on first use.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
export WARP_CACHE_PATH := $(CURDIR)/.cache/warp
export HF_HUB_OFFLINE := 1
export TRANSFORMERS_OFFLINE := 1
export HF_HUB_DISABLE_PROGRESS_BARS := 1
export ARTLANG_CACHE_DIR := $(CURDIR)/.cache/artlang

.PHONY: demo test venv clean fuzz bench

$(BIN)/python:
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	@# CPU machines take the CPU wheel of torch; a CUDA machine gets the default build from PyPI.
	$(BIN)/python -m pip install --quiet torch==2.13.0

$(VENV)/.installed: $(BIN)/python pyproject.toml constraints.txt
	$(BIN)/python -m pip install --quiet -c constraints.txt -e '.[test]'
	@touch $@

venv: $(VENV)/.installed

demo: venv
	$(BIN)/artlang demo --out out/demo

test: venv
	$(BIN)/python -m pytest -q

bench: venv
	$(BIN)/python benchmarks/run_all.py

fuzz: venv
	$(BIN)/python -m pip install --quiet '.[fuzz]'
	$(BIN)/python tests/fuzz/fuzz_parser.py -atheris_runs=20000 tests/fuzz/corpus/parser
	$(BIN)/python tests/fuzz/fuzz_urdf.py -atheris_runs=5000 tests/fuzz/corpus/urdf

clean:
	rm -rf $(VENV) .cache out
