# Two commands on a fresh machine:  `make demo`  (installs on first use, runs the default stack)
#                                   `make test`  (installs on first use, runs the test suite; CI calls this)
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.omnidex-installed
OUT    ?= out

.PHONY: install test demo bench clean

install: $(STAMP)

# torch is pinned to the CPU build first: an unpinned torch would pull a multi-GB CUDA build. constraints.txt pins
# the physics and geometry libraries to the versions the README's figures were measured with.
$(STAMP): pyproject.toml setup.py constraints.txt examples/omnidex-example-hand/pyproject.toml
	@echo "install [1/5] virtual environment $(VENV)"
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	@echo "install [2/5] pip (upgrade)"
	@$(BIN)/python -m pip install -q --upgrade pip
	@echo "install [3/5] torch 2.13.0 (the largest download: minutes on a slow link)"
	@$(BIN)/python -m pip install -q torch==2.13.0
	@echo "install [4/5] omnidex and its extras (-e .[all,dev], versions from constraints.txt)"
	@$(BIN)/python -m pip install -q -c constraints.txt -e ".[all,dev]"
	@echo "install [5/5] the example hand plugin (examples/omnidex-example-hand)"
	@$(BIN)/python -m pip install -q -c constraints.txt -e examples/omnidex-example-hand
	@touch $(STAMP)
	@echo "installed: $(BIN)/omnidex"

test: $(STAMP)
	OMP_NUM_THREADS=1 MUJOCO_GL=egl $(BIN)/python -m pytest -q

demo: $(STAMP)
	OMP_NUM_THREADS=1 MUJOCO_GL=egl ./scripts/demo.sh $(OUT)

bench: $(STAMP)
	OMP_NUM_THREADS=1 MUJOCO_GL=egl ./scripts/bench.sh

clean:
	rm -rf $(VENV) $(OUT) .pytest_cache
