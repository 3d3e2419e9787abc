# Set-up and everyday commands of aeroassist_ros. Each target bootstraps what it needs: a virtual
# environment with the pinned ROS 2 wheels and libraries of one ROS 2 distribution
# (requirements/<distro>.lock) and this package installed into it. Re-running is cheap: the
# environment is rebuilt only when a pinned file changes.
#
# ROS_DISTRO=jazzy (default): ROS 2 Jazzy (LTS) on CPython 3.12, or 3.11 where 3.12 is absent,
#   in .venv.
# ROS_DISTRO=kilted: ROS 2 Kilted on CPython 3.11, in .venv-kilted.
# PYTHON=/path/to/python overrides the interpreter search (it must be one the wheels support).

ROS_DISTRO ?= jazzy
OUT ?= out
ARGS ?=
PYTEST_ARGS ?=
LOCK_PIP_ARGS ?=

ifeq ($(ROS_DISTRO),jazzy)
VENV ?= .venv
PYTHON_VERSIONS := 3.12 3.11
else ifeq ($(ROS_DISTRO),kilted)
VENV ?= .venv-kilted
PYTHON_VERSIONS := 3.11
else
$(error ROS_DISTRO=$(ROS_DISTRO) is not supported (jazzy or kilted))
endif

LOCK := requirements/$(ROS_DISTRO).lock
VENV_ABS := $(abspath $(VENV))
BIN := $(VENV_ABS)/bin
STAMP := $(VENV_ABS)/.aeroassist-stamp
# The interface packages (aeroassist_msgs, and tf2_msgs where the environment lacks it), built
# with rosidl into the venv by interfaces/build.py; their sources are prerequisites of the stamp.
INTERFACE_SOURCES := $(shell find interfaces -type f -not -name '*.pyc' 2>/dev/null)

# The first CPython of PYTHON_VERSIONS that runs, as an absolute path: `pythonX.Y` on PATH, or a
# pyenv-installed X.Y.* (pyenv's shim runs only the versions selected, so PYENV_VERSION picks it).
FIND_PYTHON = for v in $(PYTHON_VERSIONS); do \
	  python$$v -c 'import sys; print(sys.executable)' 2>/dev/null && exit 0; \
	  for p in $$(pyenv versions --bare 2>/dev/null | grep "^$$v\.[0-9]*$$" | sort -t. -k3 -nr); do \
	    PYENV_VERSION=$$p python$$v -c 'import sys; print(sys.executable)' 2>/dev/null && exit 0; \
	  done; \
	done; exit 1
PYTHON ?= $(shell $(FIND_PYTHON))

# Nothing else to export: the package's executables put their own prefix (the venv, an ament
# prefix holding the ROS 2 libraries) on AMENT_PREFIX_PATH themselves.
export ROS_LOG_DIR ?= $(abspath $(OUT))/ros-log
export PYTHONDONTWRITEBYTECODE := 1

.PHONY: setup run test test-ros lint bench docs lock clean python

setup: $(STAMP)

python:
	@echo $(PYTHON)

$(STAMP): $(LOCK) setup.py setup.cfg package.xml $(INTERFACE_SOURCES)
	@test -n "$(PYTHON)" || { echo "error: no CPython $(PYTHON_VERSIONS) found on PATH or in pyenv (ROS 2 $(ROS_DISTRO) wheels need one of them)"; exit 1; }
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV_ABS)
	$(BIN)/python -m pip install --quiet -r $(LOCK)
	$(BIN)/python -m pip install --quiet --no-deps --no-build-isolation -e .
	$(BIN)/python interfaces/build.py --prefix $(VENV_ABS)
	@touch $(STAMP)

## The main job on its embedded default (see README "Quick start").
run: $(STAMP)
	$(BIN)/aeroassist run --out $(OUT) $(ARGS)

## The whole test suite: unit, integration, linters, packaging (colcon) checks.
test: $(STAMP)
	$(BIN)/python -m pytest $(PYTEST_ARGS)

## The tests that start ROS 2 nodes (the distribution-dependent part of the suite).
test-ros: $(STAMP)
	$(BIN)/python -m pytest -m 'ros or packaging' $(PYTEST_ARGS)

lint: $(STAMP)
	$(BIN)/python -m pytest -m lint $(PYTEST_ARGS)

## The manual (docs/manual, Sphinx) into $(OUT)/manual/index.html; any warning fails the build.
docs: $(STAMP)
	$(BIN)/python -m sphinx -W --keep-going -q -b html docs/manual $(OUT)/manual
	@echo "manual: $(OUT)/manual/index.html"

bench: $(STAMP)
	@for script in bench/*.py; do echo "== $$script"; $(BIN)/python $$script || exit 1; done

## Re-pin requirements/$(ROS_DISTRO).lock from requirements/$(ROS_DISTRO).in in a scratch
## environment (LOCK_PIP_ARGS, e.g. '-c requirements/jazzy.lock', adds pip options).
lock:
	@test -n "$(PYTHON)" || { echo "error: no CPython $(PYTHON_VERSIONS) found"; exit 1; }
	rm -rf .lock-venv-$(ROS_DISTRO) && $(PYTHON) -m venv .lock-venv-$(ROS_DISTRO)
	cd requirements && ../.lock-venv-$(ROS_DISTRO)/bin/python -m pip install --quiet --dry-run --ignore-installed \
	  --report ../.lock-venv-$(ROS_DISTRO)/report.json -r $(ROS_DISTRO).in $(LOCK_PIP_ARGS)
	.lock-venv-$(ROS_DISTRO)/bin/python requirements/pin.py .lock-venv-$(ROS_DISTRO)/report.json $(ROS_DISTRO) \
	  requirements/$(ROS_DISTRO).in > $(LOCK)
	rm -rf .lock-venv-$(ROS_DISTRO)

clean:
	rm -rf $(VENV_ABS) $(OUT) build install log *.egg-info
