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

# Every benchmark in turn; e.g. make bench BENCH_ARGS="--quick" or BENCH_ARGS="--device cuda:0".
BENCH_ARGS ?=
bench: venv
	$(BIN)/python benchmarks/run_all.py $(BENCH_ARGS)

# Fuzz the parser and the URDF loader with atheris; the seed corpora stay untouched (libFuzzer grows
# a working copy under .cache/fuzz). FUZZ_RUNS scales both runs.
FUZZ_RUNS ?= 20000
fuzz: venv
	$(BIN)/python -m pip install --quiet -c constraints.txt -e '.[fuzz]'
	rm -rf .cache/fuzz && mkdir -p .cache/fuzz && cp -r tests/fuzz/corpus/parser tests/fuzz/corpus/urdf .cache/fuzz/
	$(BIN)/python tests/fuzz/fuzz_parser.py -atheris_runs=$(FUZZ_RUNS) .cache/fuzz/parser
	$(BIN)/python tests/fuzz/fuzz_urdf.py -atheris_runs=$$(( $(FUZZ_RUNS) / 4 )) .cache/fuzz/urdf

clean:
	rm -rf $(VENV) .cache out
