# Thin wrapper over CMake + Ninja. The two commands a user needs:
#   make demo   install what is missing, build, bake the default character, run the main job
#   make test   install what is missing, build, run every test (plain, ASan+UBSan, fuzz smoke)
SHELL := /bin/bash
.PHONY: all deps build demo test test-plain test-asan test-fuzz node-deps bench clean

BUILD      ?= build
ASAN_BUILD ?= build-asan
FUZZ_BUILD ?= build-fuzz
JOBS       ?= $(shell nproc)
FUZZ_SECONDS ?= 60
# CI=true turns warnings into errors.
ifeq ($(CI),true)
WERROR := ON
else
WERROR ?= OFF
endif

all: build

deps:
	@bash scripts/deps.sh

node-deps:
	@bash scripts/node-deps.sh

$(BUILD)/build.ninja: CMakeLists.txt
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DPP_WERROR=$(WERROR)

build: deps
	@test -f $(BUILD)/build.ninja || cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DPP_WERROR=$(WERROR)
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	@bash scripts/demo.sh $(BUILD)

test: deps node-deps test-plain test-asan test-fuzz
	@echo "make test: all suites passed"

test-plain: build
	cd $(BUILD) && set -o pipefail && ctest --output-on-failure -j $(JOBS) 2>&1 | tee ctest.log
	@bash scripts/skipped.sh $(BUILD)/ctest.log plain

test-asan: deps
	@test -f $(ASAN_BUILD)/build.ninja || cmake -S . -B $(ASAN_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Debug -DPP_SANITIZE=ON -DPP_WERROR=$(WERROR)
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	cd $(ASAN_BUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  bash -c 'set -o pipefail; ctest --output-on-failure -j $(JOBS) -LE slow 2>&1 | tee ctest.log'
	@bash scripts/skipped.sh $(ASAN_BUILD)/ctest.log asan

test-fuzz: deps
	@# the bake's import and manifest are fuzzed too: PP_RUNTIME_ONLY=OFF, but only the
	@# harnesses' libraries are built (target pp_fuzz_targets: tinygltf + Draco, no CGAL).
	@# No -Werror here: the warnings gate is the gcc builds (clang adds -Wcast-align notes).
	@if [ ! -f $(FUZZ_BUILD)/build.ninja ]; then CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Debug -DPP_FUZZ=ON -DPP_RUNTIME_ONLY=OFF -DPP_WERROR=OFF; \
	 elif grep -q '^PP_RUNTIME_ONLY:BOOL=ON' $(FUZZ_BUILD)/CMakeCache.txt; then cmake -S . -B $(FUZZ_BUILD) -DPP_RUNTIME_ONLY=OFF; fi
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target pp_fuzz_targets
	bash scripts/fuzz.sh $(FUZZ_BUILD) $(FUZZ_SECONDS)

bench: build
	$(BUILD)/bin/puppet-bench

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(FUZZ_BUILD)
