# Two entry points a new user needs: `make run` and `make test`.
# Both create the virtual environment on first use.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: run test bench clean

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	$(BIN)/pip install -q -e '.[dev]'
	touch $(STAMP)

# The main job: the shipped dung beetle network, forward walking (network only until the robot lands).
run: $(STAMP)
	$(BIN)/netspec simulate networks/dung_beetle.yaml --behaviour forward_walking --steps 300 --out out/simulate --plot
	@echo "traces and plot written to out/simulate/"

test: $(STAMP)
	MUJOCO_GL=egl $(BIN)/python -m pytest -q

bench: $(STAMP)
	$(BIN)/python tools/bench_engine.py

clean:
	rm -rf $(VENV) out
