# hyoka: `make demo` runs the main job, `make test` runs every test. Both set up .venv first,
# installing what is missing (the Debian library libusb-1.0-0 that open3d needs, then the package).

PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   := .venv
STAMP  := $(VENV)/.hyoka-installed

.PHONY: setup demo test unit integration e2e bench lint clean

$(STAMP): pyproject.toml
	@if ! ldconfig -p 2>/dev/null | grep -q 'libusb-1.0.so.0'; then \
	  echo "installing Debian package libusb-1.0-0 (needed by open3d)"; \
	  if [ "$$(id -u)" = 0 ]; then apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libusb-1.0-0; \
	  else sudo apt-get update -qq && sudo DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libusb-1.0-0; fi; \
	fi
	test -x $(VENV)/bin/python || $(PYTHON) -m venv $(VENV)
	$(VENV)/bin/python -m pip install -q --upgrade pip
	$(VENV)/bin/python -m pip install -q -e '.[dev]'
	touch $(STAMP)

setup: $(STAMP)

demo: $(STAMP)
	$(VENV)/bin/python -m deploy.demo --system deploy/systems/tea.toml --seconds 300

test: $(STAMP)
	$(VENV)/bin/python -m pytest -q

unit: $(STAMP)
	$(VENV)/bin/python -m pytest -q tests/unit

integration: $(STAMP)
	$(VENV)/bin/python -m pytest -q tests/integration

e2e: $(STAMP)
	$(VENV)/bin/python -m pytest -q tests/integration/test_tea_task.py tests/integration/test_executor_actor.py -s

bench: $(STAMP)
	$(VENV)/bin/python bench/bus.py

lint: $(STAMP)
	$(VENV)/bin/ruff check .

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache .ruff_cache
