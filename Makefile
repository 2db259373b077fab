# vlib - the two commands of the README, and the benchmark.
#   make run    build, then render the demo scenes into out/
#   make check  build with warnings as errors, then run every test (and the
#               sanitizer and fuzz builds: see "reliability" below)
#   make bench  build, then measure vlib against its peers (bench/)
#   make gallery  make run, then docs/gallery/ and the README's gallery
# Each installs the Debian packages it needs when they are missing (as root;
# otherwise it prints the apt-get command) and configures CMake on first use.

BUILD   ?= build
OUT     ?= out
JOBS    ?= $(shell nproc 2>/dev/null || echo 2)
# each test's limit in make check (the slowest takes 10 s): a test that
# hangs, as a lost wake-up in the thread pool would, fails instead of
# holding CI to its own limit
TEST_TIMEOUT ?= 300
WERROR  ?= ON

DEBS_BUILD = cmake make gcc g++ pkg-config libstb-dev libcmocka-dev \
             libnifti2-dev libteem-dev zlib1g-dev libopenmpi-dev openmpi-bin
# independent readers the io tests check vlib's readers against
DEBS_CHECK = nifti-bin teem-apps python3 python3-numpy
DEBS_BENCH = python3 python3-numpy

.PHONY: all build run check bench deps deps-check deps-bench clean

all: build

# Install the Debian packages named in $(1) that are missing.
define need_debs
	@missing=""; for p in $(1); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "installing:$$missing"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null; \
	  else \
	    echo "vlib needs these Debian packages: sudo apt-get install$$missing"; exit 1; \
	  fi; \
	fi
endef

deps:
	$(call need_debs,$(DEBS_BUILD))

deps-check: deps
	$(call need_debs,$(DEBS_CHECK))

deps-bench: deps
	$(call need_debs,$(DEBS_BENCH))

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DVLIB_WERROR=$(WERROR)

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

check: deps-check build
	cd $(BUILD) && ctest --output-on-failure --timeout $(TEST_TIMEOUT) -j $(JOBS)
	$(MAKE) --no-print-directory check-asan check-tsan check-fuzz

# ---- reliability (fuzz/, tests/fault, tests/slow) ---------------------------
# make check also runs the whole suite built with AddressSanitizer and
# UndefinedBehaviorSanitizer (ASAN_BUILD; its leak checker covers the fault
# tests), the render tests and the thread pool's built with ThreadSanitizer
# (TSAN_BUILD), and each libFuzzer target for FUZZ_CHECK_SECONDS (FUZZ_BUILD,
# clang).
#   make fuzz      each fuzz target for FUZZ_SECONDS (crashes: FUZZ_BUILD/fuzz/artifacts)
#   make valgrind  each example under valgrind memcheck, into OUT
ASAN_BUILD ?= build-asan
TSAN_BUILD ?= build-tsan
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_CHECK_SECONDS ?= 5
DEBS_FUZZ = clang libclang-rt-14-dev
DEBS_VALGRIND = valgrind
SAN_CMAKE = -DVLIB_WERROR=OFF -DVLIB_EXAMPLES=OFF -DVLIB_TOOLS=OFF -DVLIB_BENCH=OFF
SAN_ENV = LSAN_OPTIONS=suppressions=$(CURDIR)/tests/fault/lsan.supp \
          UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
FUZZ_CMAKE = -DVLIB_FUZZ=ON -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
             -DBUILD_TESTING=OFF -DVLIB_EXAMPLES=OFF -DVLIB_TOOLS=OFF -DVLIB_BENCH=OFF
TSAN_TESTS = $(basename $(notdir $(wildcard tests/render/test_*.c))) test_threads

.PHONY: check-asan check-tsan check-fuzz fuzz fuzz-build valgrind deps-fuzz deps-valgrind

deps-fuzz: deps
	$(call need_debs,$(DEBS_FUZZ))

deps-valgrind: deps
	$(call need_debs,$(DEBS_VALGRIND))

# configured on first use, as $(BUILD) is
$(ASAN_BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(ASAN_BUILD) -DVLIB_ASAN=ON $(SAN_CMAKE)

$(TSAN_BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(TSAN_BUILD) -DVLIB_TSAN=ON $(SAN_CMAKE)

$(FUZZ_BUILD)/CMakeCache.txt: | deps-fuzz
	cmake -S . -B $(FUZZ_BUILD) $(FUZZ_CMAKE)

# Not under ASan: the install test (its consumers are built without the
# sanitizer and cannot link an instrumented libvlib); and the MPI tests run
# without the leak checker: Open MPI's memory at exit belongs to plugins it
# has unloaded, which no suppression can name.
check-asan: deps-check $(ASAN_BUILD)/CMakeCache.txt
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	cd $(ASAN_BUILD) && $(SAN_ENV) ctest --output-on-failure --timeout $(TEST_TIMEOUT) -j $(JOBS) -LE '^(install|mpi)$$'
	cd $(ASAN_BUILD) && $(SAN_ENV) ASAN_OPTIONS=detect_leaks=0 ctest --output-on-failure --timeout $(TEST_TIMEOUT) -j $(JOBS) -L '^mpi$$'

check-tsan: deps $(TSAN_BUILD)/CMakeCache.txt
	cmake --build $(TSAN_BUILD) -j $(JOBS) --target $(TSAN_TESTS)
	cd $(TSAN_BUILD) && TSAN_OPTIONS=halt_on_error=1 ctest --output-on-failure --timeout $(TEST_TIMEOUT) -j $(JOBS) -L render
	cd $(TSAN_BUILD) && TSAN_OPTIONS=halt_on_error=1 ctest --output-on-failure --timeout $(TEST_TIMEOUT) -R '^test_threads$$'

fuzz-build: deps-fuzz $(FUZZ_BUILD)/CMakeCache.txt
	cmake --build $(FUZZ_BUILD) -j $(JOBS)

check-fuzz: fuzz-build
	cd $(FUZZ_BUILD) && FUZZ_SECONDS=$(FUZZ_CHECK_SECONDS) ctest --output-on-failure --timeout $(TEST_TIMEOUT) -L fuzz -j $(JOBS)

fuzz: fuzz-build
	cd $(FUZZ_BUILD) && FUZZ_SECONDS=$(FUZZ_SECONDS) ctest -V -L fuzz -j $(JOBS) \
	  --timeout $$(( $(FUZZ_SECONDS) + 300 ))

valgrind: deps-valgrind build
	sh tests/fault/valgrind.sh $(BUILD) $(OUT) $(JOBS)

# the programs of examples/gallery.txt, in its order; the MRI ones fetch
# their data into $(OUT) first (examples/mri/fetch.sh)
run: build
	@sh examples/gallery.sh run $(BUILD) $(OUT)

# make run, then docs/gallery/ and the README's gallery from the registry
.PHONY: gallery
gallery: run
	@sh examples/gallery.sh publish $(OUT)

bench: deps-bench build
	bench/run.sh $(BUILD)

clean:
	rm -rf $(BUILD) $(OUT)
