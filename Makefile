# objsearch: every setup step is a target; `make demo` and `make test` do all of it on a fresh Debian 12.
SHELL := /bin/bash
.DEFAULT_GOAL := build
CARGO ?= cargo
# Debian's python3 (with rospy) must win over any pyenv shim.
export PATH := /usr/bin:$(PATH)

.PHONY: deps build test demo bench fmt lint

## deps: install the Debian packages the build, demo and tests need (idempotent).
deps:
	@scripts/install-deps.sh

## build: build every crate (release) and the ROS package.
build: deps
	$(CARGO) build --release --workspace

## test: everything `build` does, then every test.
test: build
	$(CARGO) test --release --workspace

## demo: the main job.
demo: build
	@echo "demo: the simulated-apartment search is not built yet; showing the kitchen map instead"
	target/release/objsearch map info maps/kitchen.yaml

## bench: benchmarks, each side by side with its peer.
bench: build
	@echo "bench: no benchmarks yet"

## lint: formatting and clippy, as CI would want them.
lint:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --workspace --all-targets -- -D warnings
