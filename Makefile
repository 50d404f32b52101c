# `make test` and `make demo` build everything they need from scratch:
# system packages (Debian), a Python 3.12 venv in .venv, and the project with its dev extra.
SHELL := /bin/bash
VENV := .venv
PY := $(VENV)/bin/python
# python3.12 may be a pyenv shim that refuses to run when 3.12 is not the global version.
PYTHON312 := $(shell for c in python3.12 /root/.pyenv/versions/3.12*/bin/python3.12 /usr/bin/python3.12 /usr/local/bin/python3.12; do \
	if $$c -c 'import sys; assert sys.version_info[:2] == (3, 12)' >/dev/null 2>&1; then echo $$c; break; fi; done)
SYSTEM_LIBS := /usr/lib/x86_64-linux-gnu/libusb-1.0.so.0
STAMP := $(VENV)/.installed

.PHONY: test demo lint install system-deps clean

system-deps:
	@if [ ! -e $(SYSTEM_LIBS) ] && ! ldconfig -p 2>/dev/null | grep -q libusb-1.0.so.0; then \
		echo "installing libusb-1.0-0 (needed by open3d)"; \
		(apt-get update -qq && apt-get install -y -qq libusb-1.0-0) || echo "warning: could not install libusb-1.0-0; open3d will not import"; \
	fi

$(PY):
	@if [ -z "$(PYTHON312)" ]; then echo "error: python3.12 not found (lerobot 0.6 needs Python 3.12)"; exit 2; fi
	$(PYTHON312) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip

# pybullet's sdist only enables its numpy fast path (camera images as arrays, ~10x cheaper than
# Python lists) when numpy is importable while it builds, which pip's isolated builds prevent.
# So build the wheel once without isolation into a machine-wide wheelhouse and install from it.
WHEELHOUSE ?= $(HOME)/.cache/mta-rl/wheels
PYBULLET_VERSION := 3.2.7

$(STAMP): pyproject.toml | $(PY)
	$(PY) -m pip install -q "numpy>=2.0,<2.3" "setuptools>=69" wheel
	@mkdir -p $(WHEELHOUSE)
	@ls $(WHEELHOUSE)/pybullet-$(PYBULLET_VERSION)-*.whl >/dev/null 2>&1 || { \
		echo "building pybullet $(PYBULLET_VERSION) with numpy support (about 4 minutes, once per machine)"; \
		$(PY) -m pip wheel -q --no-build-isolation --no-deps --no-cache-dir "pybullet==$(PYBULLET_VERSION)" -w $(WHEELHOUSE); }
	$(PY) -m pip install -q --find-links $(WHEELHOUSE) "pybullet==$(PYBULLET_VERSION)"
	$(PY) -m pip install -q --find-links $(WHEELHOUSE) -e ".[dev,sbx]"
	$(PY) -c "import pybullet, sys; sys.exit(0 if pybullet.isNumpyEnabled() else 'pybullet was built without numpy')"
	touch $(STAMP)

install: system-deps $(STAMP)

lint: install
	$(VENV)/bin/ruff check .

# The suite takes ~6 min on 2 cores; the outer timeout turns any hang that pytest-timeout cannot end (a
# child process joined at interpreter exit) into a failure with output, well inside CI's 90 minutes.
test: install
	$(VENV)/bin/ruff check .
	HF_HUB_OFFLINE=1 HF_DATASETS_OFFLINE=1 MPLBACKEND=Agg timeout --kill-after=60 2700 $(VENV)/bin/pytest -q

demo: install
	HF_HUB_OFFLINE=1 MPLBACKEND=Agg $(VENV)/bin/mtarl-data demo --out out/demo
	HF_HUB_OFFLINE=1 MPLBACKEND=Agg $(VENV)/bin/mtarl-perception demo --out out/demo/perception
	HF_HUB_OFFLINE=1 MPLBACKEND=Agg $(VENV)/bin/mtarl-policy demo --out out/demo/policy
	HF_HUB_OFFLINE=1 MPLBACKEND=Agg $(VENV)/bin/mtarl-eval run --agent expert --towns town01 town02 town03 \
		--max-routes 1 --densities 20 --repeats 1 --workers 2 --out out/demo/eval/expert-ground_truth
	HF_HUB_OFFLINE=1 MPLBACKEND=Agg $(VENV)/bin/mtarl-eval run --agent sac:out/demo/policy/sac/final.zip \
		--towns town01 town02 town03 --max-routes 1 --densities 20 --repeats 1 --workers 2 \
		--out out/demo/eval/sac-ground_truth
	HF_HUB_OFFLINE=1 MPLBACKEND=Agg $(VENV)/bin/mtarl-eval compare out/demo/eval/expert-ground_truth \
		out/demo/eval/sac-ground_truth --density 20 --out out/demo/eval/compare
	@echo "driving tables: out/demo/eval/expert-ground_truth/report.md, out/demo/eval/compare/"

clean:
	rm -rf $(VENV) out
