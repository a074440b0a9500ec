# harmex: every target does its own set-up (missing Debian packages, configure, build).
BUILD_DIR ?= build
ASAN_DIR ?= build-asan
JOBS ?= 2
CMAKE_FLAGS ?=
HARMEX := $(BUILD_DIR)/bin/harmex

.PHONY: all deps configure build explore test test-asan fuzz bench bench-full soak format clean

all: build

deps:
	@scripts/install-deps

configure: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j$(JOBS)

# Explore the default world (paper_room) and write the run folder with its report.
explore: build
	$(HARMEX) explore --report

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j$(JOBS)

# The same suite built with AddressSanitizer and UndefinedBehaviorSanitizer.
test-asan: deps
	@cmake -S . -B $(ASAN_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHARMEX_SANITIZE=ON \
	  -DHARMEX_BUILD_BENCH=OFF -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(ASAN_DIR) -j$(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  HARMEX_SANITIZED=1 ctest --test-dir $(ASAN_DIR) --output-on-failure -j$(JOBS)

# The libFuzzer targets of fuzz/ (the readers), built with clang++-16 under ASan and UBSan in
# build-fuzz, FUZZ_SECONDS (60) each; crashes go to fuzz/crashes/<target>/. Skipped, with a
# message, where clang++-16 is missing.
FUZZ_SECONDS ?= 60
fuzz: deps
	FUZZ_SECONDS=$(FUZZ_SECONDS) JOBS=$(JOBS) scripts/run-fuzz

bench: build
	scripts/run-bench $(BUILD_DIR)

# The full evaluation: shipped worlds and the procedural test set from many starts, and
# Table I under the paper's preset (on this 2-core machine, two runs at a time: the shipped
# worlds' 175 runs 12.5 min, the test set's 300 runs 13.5 min; HARMEX_BENCH_EMIT=DIR writes the
# job lines for GNU parallel or Slurm instead, see scripts/run-bench-full).
bench-full: build
	scripts/run-bench-full $(BUILD_DIR)

# Every generated world kind x every planner x 2D/3D x 3 seeds, each run checked against
# the true world (scripts/soak.py): build/soak/soak.md.
soak: build
	/usr/bin/python3 scripts/soak.py --harmex $(HARMEX) --checker $(BUILD_DIR)/bin/harmex_soak_check \
	  --out $(BUILD_DIR)/soak --jobs $(JOBS)

format:
	@find include src apps tests bench python fuzz -name '*.hpp' -o -name '*.cpp' | xargs clang-format -i

clean:
	rm -rf $(BUILD_DIR) $(ASAN_DIR) build-fuzz
