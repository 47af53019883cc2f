# clothlab — the README's two commands live here: `make demo` and `make test`.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.clothlab-installed
RAY_STAMP := $(VENV)/.clothlab-ray-installed
OUT    ?= out/demo

.PHONY: install ray demo test test-all bench lint format lock clean

$(STAMP): requirements.lock pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -r requirements.lock
	$(BIN)/python -m pip install --quiet --disable-pip-version-check --no-deps -e .
	@touch $(STAMP)

install: $(STAMP) ## create .venv and install the pinned dependencies and clothlab

$(RAY_STAMP): $(STAMP) requirements-ray.lock
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -r requirements-ray.lock
	@touch $(RAY_STAMP)

ray: $(RAY_STAMP) ## add the optional Ray executor (--executor ray; docs/scaling.md) to .venv

demo: install ## a short protocol suite and every start configuration (CPU, coarse); says where
	$(BIN)/clothlab demo --out $(OUT)

test: install ## the fast test suite (what CI runs)
	$(BIN)/python -m pytest

test-all: install ray ## everything but GPU tests, the slow ones included (installs Ray, chromium, LibreOffice if missing)
	@command -v chromium >/dev/null || (apt-get install -y -q chromium >/dev/null || \
		sudo apt-get install -y -q chromium >/dev/null || echo "chromium not installed: the browser test will fail")
	@command -v soffice >/dev/null || (apt-get install -y -q --no-install-recommends libreoffice-calc >/dev/null || \
		sudo apt-get install -y -q --no-install-recommends libreoffice-calc >/dev/null || \
		echo "LibreOffice not installed: the spreadsheet recompute test will fail")
	$(BIN)/python -m pytest -m "not gpu"

bench: install ## the harness (every scenario as a ratio to bare VBD), then the detailed benchmarks; results under benchmarks/results/
	$(BIN)/python benchmarks/harness.py --trial
	$(BIN)/python benchmarks/cloth_throughput.py
	$(BIN)/python benchmarks/held_towel_sensing.py
	$(BIN)/python benchmarks/control_tick.py
	$(BIN)/python benchmarks/dressing_step.py
	$(BIN)/python benchmarks/textile_actions.py

lint: install
	$(BIN)/ruff check src tests benchmarks
	$(BIN)/ruff format --check src tests benchmarks

format: install
	$(BIN)/ruff format src tests benchmarks
	$(BIN)/ruff check --fix src tests benchmarks

lock: install ## rewrite requirements.lock from the current .venv (Ray's packages stay in requirements-ray.lock)
	$(BIN)/python -m pip freeze --exclude-editable | grep -v '^clothlab' | \
		grep -vxFf requirements-ray.lock > requirements.lock.new
	mv requirements.lock.new requirements.lock

clean:
	rm -rf $(VENV) out .pytest_cache .ruff_cache
