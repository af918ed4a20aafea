# Thin wrapper: a fresh clone needs only `make experiments` and `make test`.
# Both install missing Debian packages (scripts/install_deps.sh), configure CMake in
# build/ (Release unless BUILD_TYPE says otherwise), build, and run.
BUILD      ?= build
BUILD_TYPE ?= Release
JOBS       ?= $(shell nproc)

.PHONY: all deps configure build build-cli test experiments bench clean

all: build

deps:
	@scripts/install_deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) > $(BUILD).configure.log 2>&1 \
	  || { cat $(BUILD).configure.log; exit 1; }

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# Only the command line (the main job needs nothing else; tests and benchmarks are built by
# `make test` and `make bench`).
build-cli: configure
	@cmake --build $(BUILD) -j $(JOBS) --target kickbench

test: build
	@ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

experiments: build-cli
	@scripts/run_experiments.sh $(BUILD)

bench: build
	@for b in $(BUILD)/bench/*_bench; do echo "== $$b"; $$b; done

clean:
	rm -rf $(BUILD) $(BUILD).configure.log
