# The two set-up commands of the README, and the steps they are made of.
#   make run    installs what is missing, builds, and opens the desktop app on the demo gantry
#               (lithoscan --demo); without a display it says so and runs lithoscan-cli demo
#   make test   installs what is missing, builds, and runs every test
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: run test deps configure build bench clean

run: build
	@if [ -n "$$DISPLAY$$WAYLAND_DISPLAY" ]; then \
	  $(BUILD)/bin/lithoscan --demo; \
	else \
	  echo "No display (DISPLAY is not set): running the headless lithoscan-cli demo instead of the desktop app."; \
	  $(BUILD)/bin/lithoscan-cli demo --out $(BUILD)/demo; \
	fi

test: build
	cd $(BUILD) && xvfb-run -a ctest --output-on-failure -j $(JOBS)

deps:
	scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

# Benchmarks print their figures and the ratio to their anchors; they are not tests.
# bench_viewport needs a display: without DISPLAY it runs itself again under xvfb-run -a.
bench: build
	for b in $(BUILD)/bin/bench_*; do $$b; done

clean:
	rm -rf $(BUILD)
