# The two set-up commands of the README, and the steps they are made of.
#   make run    installs what is missing, builds, and runs the main job (lithoscan-cli demo)
#   make test   installs what is missing, builds, and runs every test
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: run test deps configure build bench clean

run: build
	$(BUILD)/bin/lithoscan-cli demo --out $(BUILD)/demo

test: build
	cd $(BUILD) && xvfb-run -a ctest --output-on-failure -j $(JOBS)

deps:
	scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

# Benchmarks print their figures and the ratio to their anchors; they are not tests.
bench: build
	for b in $(BUILD)/bin/bench_*; do $$b; done

clean:
	rm -rf $(BUILD)
