# path_planning — the two commands of the README: `make demo` and `make test`.
SHELL := /bin/bash
.DEFAULT_GOAL := help
export PATH := /usr/bin:$(PATH)

.PHONY: help setup test unit rostest demo lint bench clean

help:
	@echo "make demo    the two-robot thesis test (Prueba 1, RRT then PRM), headless, with its results table"
	@echo "make test    every test: unit tests (pytest) and rostests (real rosmaster)"
	@echo "make setup   install ROS 1 (Debian packages), the venv (.venv) and the catkin workspace (.catkin_ws)"
	@echo "make bench   benchmarks (bench/), printing figures"
	@echo "make lint    catkin_lint"

setup:
	@bash tools/setup.sh

test: setup
	@bash tools/run_tests.sh all

unit: setup
	@bash tools/run_tests.sh unit

rostest: setup
	@bash tools/run_tests.sh rostest

demo: setup
	@echo "make demo: not yet — the thesis demo (menuTesis.sh, Prueba 1 with RRT and PRM) lands with the menu issue." >&2
	@exit 2

lint: setup
	@bash tools/run_tests.sh lint

bench: setup
	@source env.sh && for b in bench/*.py; do echo "== $$b"; python3 "$$b" || exit 1; done

clean:
	rm -rf build .venv .pytest_cache
