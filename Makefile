# path_planning — the two commands of the README: `make demo` and `make test`.
SHELL := /bin/bash
.DEFAULT_GOAL := help
export PATH := /usr/bin:$(PATH)

.PHONY: help setup test unit rostest integration demo reproduce lint bench soak clean

help:
	@echo "make demo    the two-robot thesis test (Prueba 1, RRT then PRM), headless, with its results table"
	@echo "make test    every test: unit tests (pytest) and rostests (real rosmaster)"
	@echo "make reproduce  every configuration of the thesis's Tables 3.1-3.4 -> results/REPRODUCTION.md"
	@echo "make setup   install ROS 1 (Debian packages), the venv (.venv) and the catkin workspace (.catkin_ws)"
	@echo "make bench   benchmarks (bench/), printing figures; BENCH=planners runs one"
	@echo "make lint    catkin_lint"
	@echo "make soak    100 goals over the fleet: arrivals, contacts, stuck runs, RSS per node (GOALS=n)"

setup:
	@bash tools/setup.sh

test: setup
	@bash tools/run_tests.sh all

unit: setup
	@bash tools/run_tests.sh unit

rostest: setup
	@bash tools/run_tests.sh rostest

integration: setup
	@bash tools/run_tests.sh integration

demo: setup
	@./menuTesis.sh --prueba 1 --algoritmo rrt --record --plot && ./menuTesis.sh --prueba 1 --algoritmo prm --record --plot

reproduce: setup
	@source env.sh && python3 scripts/pruebas reproduce --trials $${TRIALS:-10}

lint: setup
	@bash tools/run_tests.sh lint

bench: setup
	@bash tools/bench.sh

soak: setup
	@source env.sh && python3 tools/soak.py --goals $${GOALS:-100}

clean:
	rm -rf build .venv .venv-bench .pytest_cache
