PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
# test processes (pytest-xdist): one per core by default; TEST_WORKERS=0 runs in one process
TEST_WORKERS ?= auto

.PHONY: demo test check-long bench lint clean check-long-sweep check-long-tests

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

$(STAMP): $(BIN)/python pyproject.toml
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/hdtorque demo

test: $(STAMP)
	$(BIN)/ruff check src tests benchmarks examples
	$(BIN)/python -m pytest -n $(TEST_WORKERS) --dist loadfile

# check-long: every long check, each its own target (compose by adding a prerequisite)
check-long: check-long-sweep check-long-tests

# the 1000-plant Monte-Carlo sweep (issue 16): stiffness and inertia scales +-10 %,
# quasi-constant, 12 revolutions, dob-rlc and IMC, 2 local workers
check-long-sweep: $(STAMP)
	rm -rf out/check-long
	/usr/bin/time -f "check-long: %e s wall, including the cluster's start" \
		$(BIN)/hdtorque sweep quasi-constant -c dob-rlc --n 1000 --seed 1 \
		--sample plant.stiffness_scale=uniform:0.9:1.1 \
		--sample plant.inertia_scale=uniform:0.9:1.1 \
		--set scenario.revolutions=12 --workers 2 --out out/check-long

# every test marked ``long`` (fault injection over every kind, >= 1e6 closed-loop steps,
# the C export's >= 2e5-sample back-to-back replays, ...)
check-long-tests: $(STAMP)
	$(BIN)/python -m pytest -m 'long or check_long' -p no:cacheprovider -n $(TEST_WORKERS) --dist loadfile

bench: $(STAMP)
	$(BIN)/python benchmarks/run.py
	$(BIN)/python benchmarks/sweep.py --cases 600
	$(BIN)/python benchmarks/c_step.py

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks examples

clean:
	rm -rf $(VENV) build out .pytest_cache
