# Two-command set-up on a fresh Debian 12:  make test  (or make demo / make gui)
PY ?= $(shell command -v python3.11 || command -v python3)
VENV = .venv
STAMP = $(VENV)/.installed

# Folders that ruff looks at (bench/ may not exist yet in a fresh clone).
LINT_DIRS = $(wildcard floored tests bench plugins)

.PHONY: install test demo gui bench figures lint clean

install: $(STAMP)

$(STAMP): pyproject.toml scripts/system-packages.txt plugins/floored-diagonals/pyproject.toml \
		plugins/floored-room-rows/pyproject.toml
	bash scripts/setup-system.sh
	test -x $(VENV)/bin/python || $(PY) -m venv $(VENV)
	$(VENV)/bin/python -m pip install -q --upgrade pip
	$(VENV)/bin/pip install -q -e '.[test]'
	$(VENV)/bin/pip install -q -e plugins/floored-diagonals
	$(VENV)/bin/pip install -q -e plugins/floored-room-rows
	touch $@

test: $(STAMP)
	QT_QPA_PLATFORM=offscreen $(VENV)/bin/ruff check $(LINT_DIRS)
	$(VENV)/bin/lint-imports
	QT_QPA_PLATFORM=offscreen $(VENV)/bin/python -m pytest
	QT_QPA_PLATFORM=offscreen $(VENV)/bin/python -m pytest plugins/floored-diagonals/tests
	QT_QPA_PLATFORM=offscreen $(VENV)/bin/python -m pytest plugins/floored-room-rows/tests

demo: $(STAMP)
	mkdir -p out
	$(VENV)/bin/floored simulate --building lab --seed 1 -o out/lab.floored.json
	$(VENV)/bin/floored optimize out/lab.floored.json -o out/lab-optimized.floored.json
	$(VENV)/bin/floored evaluate out/lab-optimized.floored.json --plot out/lab-errors.png
	$(VENV)/bin/floored export out/lab-optimized.floored.json --to geojson -o out/lab.geojson

gui: $(STAMP)
	$(VENV)/bin/floored gui

bench: $(STAMP)
	$(VENV)/bin/python bench/accuracy.py
	$(VENV)/bin/python bench/io_speed.py
	$(VENV)/bin/python bench/optimize_speed.py
	$(VENV)/bin/python bench/export_speed.py
	QT_QPA_PLATFORM=offscreen $(VENV)/bin/python bench/gui_speed.py

figures: $(STAMP)
	$(VENV)/bin/python bench/figures.py

lint: $(STAMP)
	$(VENV)/bin/ruff check $(LINT_DIRS)
	$(VENV)/bin/ruff format --check $(LINT_DIRS)

clean:
	rm -rf $(VENV) out
