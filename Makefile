# objsearch: every setup step is a target; `make demo` and `make test` do all of it on a fresh Debian 12.
SHELL := /bin/bash
.DEFAULT_GOAL := build
# Debian's python3 (with rospy) must win over any pyenv shim.
export PATH := /usr/bin:$(PATH)
# rosrust_msg finds message packages through CMAKE_PREFIX_PATH and ROS_PACKAGE_PATH as well as ROSRUST_MSG_PATH
# (.cargo/config.toml) and regenerates every type when they change: build with neither, so a shell that has
# sourced scripts/ros-env.sh (or any ROS setup) neither rebuilds the messages nor picks up other packages.
CARGO ?= env -u CMAKE_PREFIX_PATH -u ROS_PACKAGE_PATH cargo
.PHONY: deps build test demo bench fmt lint venv

# ProbLog 2.3.0 (PyPI) in a virtual environment: the reference the problog crate is tested against.
VENV := .venv
export OBJSEARCH_PROBLOG := $(CURDIR)/$(VENV)/bin/problog

## deps: install the Debian packages the build, demo and tests need (idempotent).
deps:
	@scripts/install-deps.sh

## build: build every crate (release), among them the objsearch-* programs over C++ libraries that `objsearch`
## runs as its subcommands (objsearch-perceive3d: PCL; objsearch itself links no C++), then install the ROS
## package (node binaries, launch files, maps, genpy message classes) into the catkin-style workspace build/ws
## (see scripts/install-ros-package.sh).
build: deps
	$(CARGO) build --release --workspace
	@scripts/install-ros-package.sh

## venv: a Python virtual environment with problog==2.3.0 from PyPI (idempotent).
venv: $(VENV)/.stamp
$(VENV)/.stamp:
	/usr/bin/python3 -m venv $(VENV) || python3 -m venv $(VENV)
	$(VENV)/bin/pip install --quiet problog==2.3.0
	touch $@

## test: everything `build` does, then every test (the problog crate's against ProbLog 2.3.0).
test: build venv
	OBJSEARCH_REQUIRE_PREREQUISITES=1 $(CARGO) test --release --workspace
	@OBJSEARCH_REQUIRE_PREREQUISITES=1 scripts/run-rostests.sh

## demo: the main job: paper A's search loop (semantic map -> POMDP-IR -> move_base -> simulated robot and
## detector -> evidence) over ROS in the simulated apartment's kitchen (launch/kitchen_search.launch): first
## from pixels (perception:=vision: rgbd_sim -> object_recognition_3d, Exp. A's two runs), then with the
## oracle detector (camera_sim), then the kitchen experiments A-D (two runs each) offline.
demo: build
	@scripts/demo-vision.sh
	@scripts/demo-sim.sh
	@echo "demo: the kitchen experiments of paper A (A-D, two runs each), offline:"
	target/release/objsearch experiment kitchen --exp all --out build/demo/kitchen
	@echo "demo: belief plots and raw numbers are in build/demo/kitchen/"

## bench: benchmarks, each side by side with its peer.
bench: build venv
	mkdir -p build/bench
	target/release/objsearch bench problog --problog $(OBJSEARCH_PROBLOG)
	target/release/objsearch bench pomdp --csv build/bench/pomdp.csv --png build/bench/pomdp.png
	target/release/objsearch bench vsearch
	target/release/objsearch bench team
	target/release/objsearch bench rgbd
	target/release/objsearch bench octomap
	@scene=../shared/data/pcl/milk_cartoon_all_small_clorox.pcd; if [ -f $$scene ]; then \
	  target/release/objsearch perceive3d --model ../shared/data/pcl/milk.pcd --scene $$scene --repeat 5 \
	    --json build/bench/perceive3d.json; \
	else echo "bench perceive3d: SKIP ($$scene not found)"; fi
	@if [ -f ../shared/data/pcl/milk_cartoon_all_small_clorox.pcd ]; then \
	  target/release/objsearch bench3d milk --model ../shared/data/pcl/milk.pcd \
	    --scene ../shared/data/pcl/milk_cartoon_all_small_clorox.pcd --repeat 5; \
	else echo "bench bench3d milk: SKIP (PCL's milk scene not found)"; fi
	target/release/objsearch bench3d rendered --world maps/kitchen.world.yaml \
	  --models build/ws/share/objsearch/models3d/kitchen.json --scenes 50 --first-seed 1
	target/release/objsearch bench vision2d --csv build/bench/vision2d.csv

## lint: formatting and clippy, as CI would want them.
lint:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --workspace --all-targets -- -D warnings
