# Thin wrapper over CMake + Ninja. The two commands a user needs:
#   make demo   install what is missing, build, bake the default character, run the main job
#   make test   install what is missing, build, run every test (plain, ASan+UBSan, fuzz smoke)
#   make web    the runtime in WebAssembly (emscripten) -> $(WEB_BUILD)/site/ for a static server
SHELL := /bin/bash
.PHONY: all deps build demo test test-plain test-asan test-fuzz node-deps bench clean web bench-web

BUILD      ?= build
ASAN_BUILD ?= build-asan
FUZZ_BUILD ?= build-fuzz
WEB_BUILD  ?= build-web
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

test: deps node-deps web test-plain test-asan test-fuzz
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

# The WebAssembly runtime (runtime/web/CMakeLists.txt): libyaml and Draco's decoder from
# Debian's source packages (scripts/web-deps.sh), the default puppet baked by the native
# puppet-bake into the site. The plain ctest's web/replay compares it with the native build
# on every scenario trace; web/browser drives the page in chromium.
web: build
	@bash scripts/web-deps.sh $(WEB_BUILD)/deps >/dev/null
	@mkdir -p $(BUILD)/web
	@test $(BUILD)/web/puppet.pack -nt content/puppet/puppet.bake.yaml -a $(BUILD)/web/puppet.pack -nt $(BUILD)/bin/puppet-bake || \
	  $(BUILD)/bin/puppet-bake content/puppet/puppet.bake.yaml -o $(BUILD)/web/puppet.pack -j $(JOBS) -q
	@if [ ! -f $(WEB_BUILD)/build.ninja ] || ! grep -q '^PP_DRACO_SOURCE_DIR:PATH=/' $(WEB_BUILD)/CMakeCache.txt; then \
	  NODE_PATH=/usr/share/nodejs emcmake cmake -S runtime/web -B $(WEB_BUILD) -G Ninja \
	  -DCMAKE_BUILD_TYPE=Release -DPP_WERROR=$(WERROR) -DPP_YAML_SOURCE_DIR=$(abspath $(WEB_BUILD))/deps/libyaml-0.2.5 \
	  -DPP_DRACO_SOURCE_DIR=$(abspath $(WEB_BUILD))/deps/draco-1.5.5 -DPP_WEB_PACK=$(abspath $(BUILD))/web/puppet.pack; fi
	NODE_PATH=/usr/share/nodejs cmake --build $(WEB_BUILD) -j $(JOBS)
	@echo "make web: $(WEB_BUILD)/site/ holds the page, the module, the shaders and the default puppet."
	@echo "  On a phone (a secure context is needed for WebXR and the motion sensors), from this machine:"
	@echo "    $(BUILD)/bin/puppet-view $(BUILD)/web/puppet.pack --sm content/puppet/puppet.sm.yaml --phone --listen 0.0.0.0 --site $(WEB_BUILD)/site"
	@echo "  it prints the page's address, https://HOST:8443/ar/: open it on a phone on the same network (the browser"
	@echo "  warns once about the self-signed certificate; the README says how to accept it)."
	@echo "  Any static HTTPS server works too; on this machine http://localhost counts as secure:"
	@echo "    python3 -m http.server -d $(WEB_BUILD)/site 8000   ->   http://localhost:8000/ (?pack=URL&sm=URL&trace=URL)"

# Cost per character update, WASM in node vs native puppet-run, same machine, same run;
# then the browser figures (download, first frame, frame time against puppet-view).
bench-web: web
	node tests/web/bench_web.mjs --module $(WEB_BUILD)/site/pp_web.js --run $(BUILD)/bin/puppet-run-nophysics \
	  --pack $(BUILD)/web/puppet.pack --sm content/puppet/puppet.sm.yaml --traces content/puppet/traces
	node tests/web/web_figures.mjs --view $(BUILD)/bin/puppet-view --site $(WEB_BUILD)/site \
	  --run $(BUILD)/bin/puppet-run-nophysics --sm content/puppet/puppet.sm.yaml --work $(BUILD)/web-figures

bench: build
	$(BUILD)/bin/puppet-bench

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(FUZZ_BUILD) $(WEB_BUILD)
