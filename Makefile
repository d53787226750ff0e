# The two commands a newcomer needs: `make run` (the main job, defaults) and `make test`.
# Each installs what it needs first (idempotently) into .venv.
PY := .venv/bin/python

.PHONY: setup setup-dev run test bench
setup:
	bash scripts/setup.sh
setup-dev:
	bash scripts/setup.sh dev,figures,launchers,ray,pipeline,bench
run: setup
	$(PY) -m sacr2 $(ARGS)
test: setup-dev
	$(PY) -m pytest $(ARGS)
bench:
	bash scripts/setup.sh bench
	$(PY) -m sacr2.bench $(ARGS)
