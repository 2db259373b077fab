# vlib - the two commands of the README, and the benchmark.
#   make run    build, then render the demo scenes into out/
#   make check  build with warnings as errors, then run every test
#   make bench  build, then measure vlib against its peers (bench/)
#   make gallery  make run, then docs/gallery/ and the README's gallery
# Each installs the Debian packages it needs when they are missing (as root;
# otherwise it prints the apt-get command) and configures CMake on first use.

BUILD   ?= build
OUT     ?= out
JOBS    ?= $(shell nproc 2>/dev/null || echo 2)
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
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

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
