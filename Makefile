# dodeca — the two set-up commands (README): `make demo` and `make test`.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

.PHONY: all deps configure build demo test bench fuzz clean

all: build

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) $(CMAKE_FLAGS) >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# The main job: out/report.html with its pictures, for every built-in configuration.
demo: build
	@./$(BUILD)/dodeca report --out out
	@echo "demo: open out/report.html"

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# Benchmarks (not part of `make test`): every bench/*_bench driver, then the ratio scripts.
bench: build
	@bash scripts/run-benchmarks.sh $(BUILD)

clean:
	@rm -rf $(BUILD) build-fuzz out

# Fuzz the configuration parser (libFuzzer): a clang build in build-fuzz/ (its own folder, so
# `make test` never needs clang), target fuzz_config_run; FUZZ_SECONDS=60 by default.
fuzz: deps
	@bash scripts/fuzz-config.sh $(or $(FUZZ_SECONDS),60)
