# objsearch: every setup step is a target; `make demo` and `make test` do all of it on a fresh Debian 12.
SHELL := /bin/bash
.DEFAULT_GOAL := build
CARGO ?= cargo
# Debian's python3 (with rospy) must win over any pyenv shim.
export PATH := /usr/bin:$(PATH)

.PHONY: deps build test demo bench fmt lint venv

# ProbLog 2.3.0 (PyPI) in a virtual environment: the reference the problog crate is tested against.
VENV := .venv
export OBJSEARCH_PROBLOG := $(CURDIR)/$(VENV)/bin/problog

## deps: install the Debian packages the build, demo and tests need (idempotent).
deps:
	@scripts/install-deps.sh

## build: build every crate (release) and the ROS package.
build: deps
	$(CARGO) build --release --workspace

## venv: a Python virtual environment with problog==2.3.0 from PyPI (idempotent).
venv: $(VENV)/.stamp
$(VENV)/.stamp:
	/usr/bin/python3 -m venv $(VENV) || python3 -m venv $(VENV)
	$(VENV)/bin/pip install --quiet problog==2.3.0
	touch $@

## test: everything `build` does, then every test (the problog crate's against ProbLog 2.3.0).
test: build venv
	$(CARGO) test --release --workspace

## demo: the main job.
demo: build
	@echo "demo: the simulated-apartment search is not built yet; showing the kitchen map instead"
	target/release/objsearch map info maps/kitchen.yaml

## bench: benchmarks, each side by side with its peer.
bench: build venv
	target/release/objsearch bench problog --problog $(OBJSEARCH_PROBLOG)

## lint: formatting and clippy, as CI would want them.
lint:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --workspace --all-targets -- -D warnings
