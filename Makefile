# make run   - set up .venv (if missing) and run the main job on its embedded defaults
# make test  - set up .venv (if missing) and run the test suite
PYTHON ?= python3
VENV := .venv
STAMP := $(VENV)/.installed

.PHONY: run test bench clean

$(STAMP): pyproject.toml
	test -x $(VENV)/bin/python || $(PYTHON) -m venv $(VENV)
	$(VENV)/bin/python -m pip install -q --upgrade pip
	# torch 2.13.0 first and pinned: the CPU build (a looser spec can pull a multi-GB CUDA build).
	$(VENV)/bin/python -m pip install -q torch==2.13.0
	$(VENV)/bin/python -m pip install -q -e ".[dev]"
	touch $(STAMP)

run: $(STAMP)
	$(VENV)/bin/ahc-reproduce

test: $(STAMP)
	$(VENV)/bin/ruff check ahc tests bench scripts --select E,F,W
	$(VENV)/bin/python -m pytest -q -n auto --maxprocesses=4 --dist worksteal; rc=$$?; [ $$rc -eq 5 ] && echo "no tests collected" && rc=0; exit $$rc

bench: $(STAMP)
	$(VENV)/bin/python bench/wave_synthesis.py
	$(VENV)/bin/python bench/env_throughput.py
	$(VENV)/bin/python bench/evaluate_speed.py

clean:
	rm -rf $(VENV) build *.egg-info
