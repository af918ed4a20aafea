# Thin wrapper: a fresh clone needs only `make experiments` and `make test`.
# Both install missing Debian packages (scripts/install_deps.sh), configure CMake in
# build/ (Release unless BUILD_TYPE says otherwise), build, and run.
BUILD      ?= build
BUILD_TYPE ?= Release
JOBS       ?= $(shell nproc)

.PHONY: all deps configure build build-cli test experiments gate battery bench sanitize tsan fuzz fuzz-build clean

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

# The release gate on the checked-in baseline (results/baseline; docs/gate.md): fails on FAIL
# (and bad input), warns on INCONCLUSIVE after the last stage, passes on PASS.
gate: build-cli
	@status=0; $(BUILD)/kickbench gate --gate experiments/gate/gate.toml --baseline results/baseline \
	  --out results/gate || status=$$?; \
	if [ $$status -eq 3 ]; then echo "gate: WARNING: INCONCLUSIVE after the last stage (results/gate/gate.md)"; \
	elif [ $$status -ne 0 ]; then echo "gate: FAIL (status $$status; results/gate/gate.md)"; exit 1; fi

# The discrepancy workflow's full battery (docs/discrepancy.md): effects hidden in synthetic
# data, the verdicts scored; results/discrepancy_battery/battery.md, then REPORT.md refreshed.
# BATTERY_ARGS: e.g. --per-effect 3 --nulls 6 --outside 3 --kinds joints,ball,kicks.
BATTERY_ARGS ?= --per-effect 1 --nulls 2 --outside 1 --kinds joints,ball --seed 2026
battery: build
	@$(BUILD)/battery/discrepancy_battery --out results/discrepancy_battery $(BATTERY_ARGS)
	@$(BUILD)/kickbench report --results results --suites "$$(for s in experiments/table*.toml \
	  $$(ls experiments/*.toml | grep -v '/table'); do n=$$(basename $$s .toml); \
	  [ -f results/$$n/table.md ] && echo $$n; done | paste -sd, -)"

bench: build
	@for b in $(BUILD)/bench/*_bench; do echo "== $$b"; $$b; done

# AddressSanitizer + UndefinedBehaviorSanitizer: a separate build in build-sanitize (the tests
# and the binary, no benchmarks), then every test (docs/testing.md). Any report fails the run.
# Open MPI's own leaks are suppressed (tests/sanitizers/lsan.supp); the MPI ranks use the slow
# unwinder so that those leaks' stacks reach Open MPI's libraries, and the MPI tests run one at
# a time (ranks slowed by the unwinder and a parallel test miss the MPI tests' deadlines).
SANITIZE_FLAGS = -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
SANITIZE_ENV = ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  KICKBENCH_MPI_RANK_ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:fast_unwind_on_malloc=0 \
  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitizers/lsan.supp:print_suppressions=0
sanitize: deps
	@cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS="$(SANITIZE_FLAGS)" \
	  -DCMAKE_EXE_LINKER_FLAGS="$(SANITIZE_FLAGS)" > build-sanitize.configure.log 2>&1 \
	  || { cat build-sanitize.configure.log; exit 1; }
	@cmake --build build-sanitize -j $(JOBS) --target all_tests
	@$(SANITIZE_ENV) ctest --test-dir build-sanitize --output-on-failure -j $(JOBS) -E '^MpiCliTest[.]'
	@$(SANITIZE_ENV) ctest --test-dir build-sanitize --output-on-failure -j 1 -R '^MpiCliTest[.]'

# ThreadSanitizer on the parallel trial runner: a 30-kick condition on 2 threads (build-tsan).
tsan: deps
	@cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS="-fsanitize=thread" \
	  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" > build-tsan.configure.log 2>&1 \
	  || { cat build-tsan.configure.log; exit 1; }
	@cmake --build build-tsan -j $(JOBS) --target kickbench
	@TSAN_OPTIONS=halt_on_error=1 build-tsan/kickbench kick --trials 30 --threads 2 --out build-tsan/tsan_kick

# libFuzzer on every reader (fuzz/, docs/testing.md): clang-14 with ASan + UBSan in build-fuzz,
# then each target for FUZZ_SECONDS (default 60) on a seed corpus made from the repository's
# files (scripts/fuzz.sh). Any crash, exception other than an input error, hang or leak fails.
FUZZ_SECONDS ?= 60
FUZZ_FLAGS = -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
fuzz-build: deps
	@cmake -S . -B build-fuzz -DKICKBENCH_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" -DCMAKE_CXX_FLAGS="$(FUZZ_FLAGS)" \
	  > build-fuzz.configure.log 2>&1 || { cat build-fuzz.configure.log; exit 1; }
	@cmake --build build-fuzz -j $(JOBS) --target fuzz_targets

fuzz: fuzz-build
	@scripts/fuzz.sh build-fuzz $(FUZZ_SECONDS)

clean:
	rm -rf $(BUILD) $(BUILD).configure.log build-sanitize build-sanitize.configure.log build-tsan build-tsan.configure.log \
	  build-fuzz build-fuzz.configure.log
