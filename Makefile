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

$(STAMP): pyproject.toml | $(PY)
	$(PY) -m pip install -q -e ".[dev]"
	touch $(STAMP)

install: system-deps $(STAMP)

lint: install
	$(VENV)/bin/ruff check .

test: install
	$(VENV)/bin/ruff check .
	HF_HUB_OFFLINE=1 HF_DATASETS_OFFLINE=1 MPLBACKEND=Agg $(VENV)/bin/pytest -q

demo: install
	MPLBACKEND=Agg $(VENV)/bin/mtarl-data demo --out out/demo

clean:
	rm -rf $(VENV) out
