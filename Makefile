# make run: set up .venv and run oscillator + diagnostics (bringup) and the live page until Ctrl-C.
# make test: set up .venv and run the test suite.
# The first interpreter that runs and is a CPython the ROS 2 Jazzy wheels exist for.
PYTHON ?= $(shell for p in python3 python3.12 python3.11 python3.13 python3.10; do \
	$$p -c 'import sys; sys.exit(not (3, 10) <= sys.version_info[:2] <= (3, 13))' \
	>/dev/null 2>&1 && { echo $$p; break; }; done)
VENV ?= .venv
VENV_PYTHON := $(VENV)/bin/python
INSTALLED := $(VENV)/.installed
PACKAGE_FILES := requirements.txt setup.py setup.cfg package.xml resource/sdof_ros \
	$(wildcard config/*.yaml config/models/*.yaml config/tables/*.csv launch/*.py \
	urdf/*.urdf rviz/*.rviz)

# DDS discovery stays on this machine unless the caller says otherwise.
export ROS_AUTOMATIC_DISCOVERY_RANGE ?= LOCALHOST

.PHONY: run test bench setup clean

setup: $(INSTALLED)

$(INSTALLED): $(PACKAGE_FILES) $(shell find sdof_ros -name '*.py')
	@test -n "$(PYTHON)" || { echo 'no CPython 3.10-3.13 found (the ROS 2 Jazzy wheels need one);' \
		'set PYTHON=python3.x'; exit 1; }
	test -x $(VENV_PYTHON) || $(PYTHON) -m venv $(VENV)
	$(VENV_PYTHON) -m pip install --quiet -r requirements.txt
	$(VENV_PYTHON) -m pip install --quiet --no-deps --no-build-isolation --force-reinstall .
	touch $@

# The live page of make run: make run VIEWER_PORT=8081, VIEWER_ADDRESS=0.0.0.0 for the network.
VIEWER_PORT ?= 8080
VIEWER_ADDRESS ?= 127.0.0.1

# The viewer runs in a process of its own, so that drawing the page never takes the
# oscillator's CPU or GIL; it prints the page's address, and stops when bringup does.
run: $(INSTALLED)
	$(VENV)/bin/viewer --port $(VIEWER_PORT) --address $(VIEWER_ADDRESS) & viewer=$$!; \
	trap 'kill -INT $$viewer 2>/dev/null; wait $$viewer' EXIT INT TERM; \
	$(VENV)/bin/bringup --ros-args --params-file config/default.yaml

test: $(INSTALLED)
	$(VENV_PYTHON) -m pytest test -rs --durations=15 -n 2

# The benchmark suite (about 40 minutes): figures for docs/benchmarks.md, not pass/fail.
bench: $(INSTALLED)
	$(VENV_PYTHON) benchmarks/bench_sleep.py
	$(VENV_PYTHON) benchmarks/bench_integrator.py
	$(VENV_PYTHON) benchmarks/bench_offline.py
	$(VENV_PYTHON) benchmarks/bench_latency.py
	$(VENV_PYTHON) benchmarks/bench_rates.py
	$(VENV_PYTHON) benchmarks/bench_floor_ratio.py
	$(VENV_PYTHON) benchmarks/bench_diagnostics.py
	$(VENV_PYTHON) benchmarks/bench_liveness.py
	$(VENV_PYTHON) benchmarks/bench_group.py
	$(VENV_PYTHON) benchmarks/bench_step_cost.py
	$(VENV_PYTHON) benchmarks/bench_storms.py
	$(VENV_PYTHON) benchmarks/bench_viewer.py

clean:
	rm -rf $(VENV) build install log .pytest_cache *.egg-info
