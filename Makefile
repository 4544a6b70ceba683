# Build and test the shoring workspace on Debian 12.
#
#   make demo       install what is missing, build, and run the mission of thesis 6.2
#                   environment 4 in simulation (headless); prints the report folder
#   make plan-demo  plan the same tower from the CLI only (no simulation)
#   make test       install what is missing, build, lint, run every test, print the totals
#
# Helper targets: deps (apt + venv), apt, venv, workspace, build, lint, format, run-tests,
# clean (workspace), distclean (workspace and venv). PKGS="a b" limits build and run-tests.
#
# Layout: the repository root is the catkin source space. The catkin_tools workspace lives in
# .catkin_ws/ (build/, devel/, logs/, ros_home/), the PyPI tools in .venv/; both are
# gitignored and carry a CATKIN_IGNORE marker so package crawling skips them.

SHELL := /bin/bash
.SHELLFLAGS := -e -o pipefail -c
.DEFAULT_GOAL := help
.NOTPARALLEL:
.PHONY: help demo plan-demo test test-missions deps apt venv workspace build lint format run-tests clean distclean

ROOT := $(abspath $(dir $(lastword $(MAKEFILE_LIST))))
VENV := $(ROOT)/.venv
WS := $(ROOT)/.catkin_ws
DEVEL_SETUP := $(WS)/devel/setup.bash
# ROS's Python on Debian. A `python3` found first on PATH may be another interpreter without ROS.
SYS_PYTHON := /usr/bin/python3

# Environment of every recipe: the venv's tools first, ROS's Python, no user site-packages,
# and a writable ROS home so that rostest can start a master and write its logs.
export PATH := $(VENV)/bin:$(PATH)
export ROS_PYTHON_VERSION := 3
export PYTHONNOUSERSITE := 1
export PYTHONDONTWRITEBYTECODE := 1
export ROS_HOME := $(WS)/ros_home
export ROS_LOG_DIR := $(WS)/ros_home/log
# Nodes talk over loopback by address, so tests need no working name lookup (a minimal
# machine may even lack /etc/hosts); a ROS_HOSTNAME or ROS_IP of the caller wins.
ifeq ($(origin ROS_HOSTNAME)$(origin ROS_IP),undefinedundefined)
export ROS_IP := 127.0.0.1
endif
export DEBIAN_FRONTEND := noninteractive

CATKIN_CONFIG_ARGS := --init --source-space $(ROOT) \
	--build-space build --devel-space devel --log-space logs \
	--merge-devel --no-install \
	--cmake-args -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCATKIN_ENABLE_TESTING=ON \
	  -DPYTHON_EXECUTABLE=$(SYS_PYTHON) -DPYTEST_EXECUTABLE=$(VENV)/bin/pytest
CATKIN_UI := --no-status --no-notify

# C/C++ sources checked by clang-format, and Python scripts without a .py suffix for ruff.
PRUNE := \( -path ./.git -o -path ./.venv -o -path ./.catkin_ws -o -path ./build \
	-o -path ./devel -o -path ./install -o -path ./logs \) -prune
CXX_FILES = $(shell cd $(ROOT) && find . $(PRUNE) -o -type f \( -name '*.c' -o -name '*.cc' \
	-o -name '*.cpp' -o -name '*.cxx' -o -name '*.h' -o -name '*.hh' -o -name '*.hpp' \) -print)
PY_SCRIPTS = $(shell cd $(ROOT) && find . $(PRUNE) -o -type f ! -name '*.*' -print \
	| while read -r f; do head -n1 "$$f" | grep -qE '^\#!.*python' && echo "$$f"; done)

DEMO_PROBLEM := shoring_task_planner/problems/shoring_table6_1_variant4.yaml

DEMO_ENV ?= 4

help:
	@echo "make demo   install what is missing, build, run the mission of environment $(DEMO_ENV) in simulation"
	@echo "make plan-demo   plan $(DEMO_PROBLEM) from the CLI"
	@echo "make test   install what is missing, build, lint, run all tests, print the totals"

# ---------------------------------------------------------------------------------------------
# The mission in simulation: progress per action, a rosbag and a report folder (printed at the
# end: plan.txt, metrics.json, top.png, tower.png); fails when the tower check fails.
demo: build
	cd $(ROOT) && . $(DEVEL_SETUP) && rosrun shoring_bringup mission_demo --env $(DEMO_ENV)

plan-demo: build
	cd $(ROOT) && . $(DEVEL_SETUP) && \
	  rosrun shoring_task_planner plan $(DEMO_PROBLEM) --opt length,toggle,action --verifier thesis

test: build lint run-tests

# Every mission rostest of shoring_tests (the four environments and the three faults), one after
# the other, without the rest of `make test` (which runs all but obstacle). rostest exits 0 also
# when its test failed: its summary line tells.
MISSION_TESTS ?= env1 env2 env3 env4 block_slip obstacle arm_goal_fails
test-missions: build
	@. $(DEVEL_SETUP) && failed=""; \
	for t in $(MISSION_TESTS); do \
	  echo "== rostest shoring_tests mission_$$t.test"; \
	  out=$$(mktemp); \
	  rostest --text shoring_tests mission_$$t.test 2>&1 | tee $$out || true; \
	  grep -q 'RESULT: SUCCESS' $$out || failed="$$failed $$t"; rm -f $$out; \
	done; \
	if [ -n "$$failed" ]; then echo "missions failed:$$failed"; exit 1; fi; \
	echo "missions: all of $(MISSION_TESTS) passed"

# ---------------------------------------------------------------------------------------------
deps: apt venv

# Installs only missing Debian packages (apt-get update only then).
apt:
	@date -u "+== %T UTC: make apt"
	@$(ROOT)/deps/install-apt.sh $(ROOT)/deps/apt.txt

# The venv is (re)made from ROS's Python; pip runs only when deps/requirements.txt changed.
venv: apt
	@if [ ! -x $(VENV)/bin/python ] || ! grep -qx 'home = /usr/bin' $(VENV)/pyvenv.cfg; then \
	  echo "venv: creating $(VENV) from $(SYS_PYTHON)"; \
	  rm -rf $(VENV); \
	  $(SYS_PYTHON) -m venv --system-site-packages $(VENV); \
	fi
	@touch $(VENV)/CATKIN_IGNORE
	@if cmp -s $(ROOT)/deps/requirements.txt $(VENV)/.requirements.installed; then \
	  echo "venv: deps/requirements.txt unchanged, skipping pip"; \
	else \
	  $(VENV)/bin/pip install --disable-pip-version-check -r $(ROOT)/deps/requirements.txt \
	    </dev/null; \
	  cp $(ROOT)/deps/requirements.txt $(VENV)/.requirements.installed; \
	fi

# catkin_tools workspace in .catkin_ws with the repository root as its source space;
# reconfigured only when the arguments change.
workspace: venv
	@mkdir -p $(WS) $(ROS_LOG_DIR)
	@touch $(WS)/CATKIN_IGNORE
	@if [ "$$(cat $(WS)/.config-args 2>/dev/null)" != '$(CATKIN_CONFIG_ARGS)' ]; then \
	  catkin config --workspace $(WS) $(CATKIN_CONFIG_ARGS); \
	  echo '$(CATKIN_CONFIG_ARGS)' > $(WS)/.config-args; \
	fi

# PKGS=pkg1 pkg2 limits build and run-tests to those packages (and what they depend on).
PKGS ?=

build: workspace
	@date -u "+== %T UTC: make build"
	catkin build --workspace $(WS) $(CATKIN_UI) --summarize $(PKGS)

# ---------------------------------------------------------------------------------------------
lint: venv
	@date -u "+== %T UTC: make lint"
	cd $(ROOT) && ruff check . $(PY_SCRIPTS)
	cd $(ROOT) && ruff format --check . $(PY_SCRIPTS)
	@cd $(ROOT) && if [ -n "$(strip $(CXX_FILES))" ]; then \
	  echo "clang-format --dry-run -Werror $(words $(CXX_FILES)) files"; \
	  clang-format --dry-run -Werror $(CXX_FILES); \
	else \
	  echo "clang-format: no C/C++ files"; \
	fi

# Rewrites files: ruff's fixes and formatting, clang-format in place.
format: venv
	cd $(ROOT) && ruff check --fix . $(PY_SCRIPTS)
	cd $(ROOT) && ruff format . $(PY_SCRIPTS)
	@cd $(ROOT) && if [ -n "$(strip $(CXX_FILES))" ]; then clang-format -i $(CXX_FILES); fi

# Runs the run_tests target of every package (pytest, gtest, rostest), then sums up all JUnit
# results with catkin_test_results; fails when a test failed or errored, or a target failed.
# One package at a time (-p 1): the drivers' and simulators' tests run soft real-time loops
# (SYNC, heartbeats, control at 10-50 ms) that another package's tests on the same 2 cores
# can starve into false timeouts.
# A whole-run limit (TEST_TIME_LIMIT_S, default 75 min) below CI's 90 min, so a hung test ends
# with the totals of what ran rather than no output; each pytest test has its own limit too
# (SHORING_PYTEST_TIMEOUT_S in cmake/shoring_pytest.cmake) and each rostest its time-limit.
# The output streams as the tests run (--interleave-output), so a log cut short still shows
# which test was running.
TEST_TIME_LIMIT_S ?= 4500
run-tests:
	@date -u "+== %T UTC: make run-tests"
	@rm -rf $(WS)/build/*/test_results
	@. $(DEVEL_SETUP) && \
	rc=0; \
	timeout --kill-after=60 $(TEST_TIME_LIMIT_S) \
	  catkin test --workspace $(WS) $(CATKIN_UI) -p 1 --interleave-output --continue-on-failure $(PKGS) || rc=$$?; \
	echo; \
	if [ $$rc -eq 124 ] || [ $$rc -eq 137 ]; then \
	  echo "catkin test stopped after TEST_TIME_LIMIT_S=$(TEST_TIME_LIMIT_S) s: the results below are those of the tests that ended"; \
	fi; \
	results_rc=0; \
	catkin_test_results $(WS)/build --all --verbose 2>&1 | tee $(WS)/test_results.txt \
	  || results_rc=$$?; \
	summary=$$(grep -E '^Summary: [0-9]+ tests' $(WS)/test_results.txt | tail -n1); \
	read -r total errors failures skipped < <(echo "$$summary" \
	  | sed -E 's/^Summary: ([0-9]+) tests, ([0-9]+) errors, ([0-9]+) failures, ([0-9]+) skipped.*/\1 \2 \3 \4/'); \
	total=$${total:-0}; errors=$${errors:-0}; failures=$${failures:-0}; skipped=$${skipped:-0}; \
	passed=$$((total - errors - failures - skipped)); \
	failed=$$((errors + failures)); \
	if [ $$rc -ne 0 ] && [ $$failed -eq 0 ]; then \
	  echo "catkin test exited with $$rc: a test target failed to build or run"; \
	fi; \
	echo "Tests: $$passed passed, $$failed failed, $$skipped skipped"; \
	[ $$rc -eq 0 ] && [ $$results_rc -eq 0 ] && [ $$failed -eq 0 ]

# ---------------------------------------------------------------------------------------------
clean:
	rm -rf $(WS)

distclean: clean
	rm -rf $(VENV)
