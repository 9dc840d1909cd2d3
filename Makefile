# dodeca — the two set-up commands (README): `make demo` and `make test`.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

.PHONY: all deps configure build demo test bench fuzz sanitize sanitize-bounds clean

all: build

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) $(CMAKE_FLAGS) >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# The main job: out/report.html with its pictures, for every built-in configuration. Builds only
# what it runs: the CLI with its libraries, and the designer page (`dodeca serve`); `make test`
# builds the rest (tests, benchmarks, Python package, dodeca-mpi).
DEMO_TARGETS = dodeca_cli $(if $(shell command -v node 2>/dev/null),dodeca_web)
demo: configure
	@cmake --build $(BUILD) -j $(JOBS) --target $(DEMO_TARGETS)
	@./$(BUILD)/dodeca report --out out
	@echo "demo: open out/report.html"

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# Benchmarks (not part of `make test`): every bench/*_bench driver, then the ratio scripts.
bench: build
	@bash scripts/run-benchmarks.sh $(BUILD)

clean:
	@rm -rf $(BUILD) build-fuzz build-sanitize out

# Fuzz the parsers of user input (libFuzzer): a clang build in build-fuzz/ (its own folder, so
# `make test` never needs clang): the configuration loader, --set overrides and the HTTP API's
# evaluate body, FUZZ_SECONDS=60 each by default.
fuzz: deps
	@bash scripts/fuzz-config.sh $(or $(FUZZ_SECONDS),60)

# The test suite under AddressSanitizer and UBSan in build-sanitize/ (-DDODECA_SANITIZE=ON); any
# report fails the test. TESTS=REGEX runs a subset (ctest -R). The whole suite takes about 50 min
# on 2 cores; third-party leaks are suppressed by scripts/lsan.supp, nothing else.
SANITIZE_ENV = ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
	UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	LSAN_OPTIONS=suppressions=$(CURDIR)/scripts/lsan.supp:print_suppressions=0
sanitize: deps
	@cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDODECA_SANITIZE=ON >/dev/null
	@cmake --build build-sanitize -j $(JOBS)
	@cd build-sanitize && $(SANITIZE_ENV) ctest --output-on-failure -j $(JOBS) $(if $(TESTS),-R '$(TESTS)')

# The sanitizer run of CI: the same build folder, only the fast module suites (geometry, config,
# dynamics, allocation), run directly; about 10 min from scratch on 2 cores.
SANITIZE_FAST_MODULES ?= geometry config dynamics allocation
sanitize-fast: deps
	@cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDODECA_SANITIZE=ON >/dev/null
	@cmake --build build-sanitize -j $(JOBS) --target $(SANITIZE_FAST_MODULES:%=dodeca_%_tests)
	@set -e; for m in $(SANITIZE_FAST_MODULES); do \
	  echo "sanitize-fast: $$m"; $(SANITIZE_ENV) ./build-sanitize/tests/dodeca_$${m}_tests --gtest_brief=1; done

# The certified bounds of the optimize suite (certify, allocation rows, all-animals bounds) under
# the same sanitizers: not in CI (the optimize build adds about 11 min, the tests about 7 min on
# 2 cores); run after a change to them.
SANITIZE_BOUNDS_TESTS = Certify*:AllAnimalsBound.*:AllocationBound.*
sanitize-bounds: deps
	@cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDODECA_SANITIZE=ON >/dev/null
	@cmake --build build-sanitize -j $(JOBS) --target dodeca_optimize_tests
	@$(SANITIZE_ENV) ./build-sanitize/tests/dodeca_optimize_tests --gtest_filter='$(SANITIZE_BOUNDS_TESTS)' --gtest_brief=1

# The fuzz smoke of CI: every target (configuration loader, --set parser, HTTP evaluate body) for
# 60 s each from its committed corpus. The evaluate target links every module: from scratch the
# clang build takes about 7 min on 2 idle cores, the other two need only the config module.
fuzz-smoke: deps
	@bash scripts/fuzz-config.sh $(or $(FUZZ_SECONDS),60)
