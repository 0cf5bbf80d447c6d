# Two entry points a new user needs: `make run` and `make test`. Both install what a fresh
# Debian/Ubuntu machine lacks (tools/system-deps.sh) and create the virtual environment with
# every extra (netspec[all] + the test tools), at the versions in constraints.txt.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: run test bench trials experiments clean

$(STAMP): pyproject.toml constraints.txt
	PY=$(PY) sh tools/system-deps.sh
	$(PY) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	$(BIN)/pip install -q -c constraints.txt -e '.[dev]'
	# the editor's YAML language server, which tests/test_editor.py drives over stdio
	npm install --prefix $(VENV)/node --no-audit --no-fund --silent yaml-language-server@1.25.0
	touch $(STAMP)

# The main job: the shipped dung beetle robot walking forward on flat ground in MuJoCo (120 s),
# with metrics, time series, plots and a video.
run: $(STAMP)
	rm -rf out/run out/run.partial out/run.mp4
	MUJOCO_GL=egl $(BIN)/netspec run --out out/run --video out/run.mp4

# The shipped experiment files (one per paper figure; docs/running.md): results, summaries and
# reports in out/experiments/<name>/, resumed if interrupted.
# Every experiment runs even when an earlier one misses an expectation; the target fails at the
# end if any did (netspec experiment exits 1 for a missed expectation).
experiments: $(STAMP)
	status=0; for f in experiments/*.yaml; do \
	  MUJOCO_GL=egl $(BIN)/netspec experiment $$f --out out/experiments/$$(basename $$f .yaml) \
	    || status=1; done; exit $$status

# Every shipped experiment (~15 min on 2 cores), then docs/experiments.md and its figures
# rewritten from their results (refused unless every trial is there, as shipped; a missed
# expectation is reported on the page, marked FAILED, and fails the target).
trials: $(STAMP)
	status=0; $(MAKE) experiments || status=1; \
	  MUJOCO_GL=egl $(BIN)/python tools/experiments_page.py && exit $$status

test: $(STAMP)
	$(BIN)/ruff check netspec tests tools examples
	MUJOCO_GL=egl $(BIN)/python -m pytest -q

bench: $(STAMP)
	$(BIN)/python tools/bench_engine.py
	$(BIN)/python tools/bench_sim.py
	$(BIN)/python tools/bench_experiment.py

clean:
	rm -rf $(VENV) out
