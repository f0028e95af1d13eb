# seqsync developer entry points. The README's two commands:
#   make demo   install dependencies, build (Release, build/), run the demo (scripts/demo.sh)
#   make test   install dependencies, run everything CI checks (scripts/test.sh)
# Also: make build | deps | fuzz | format | tidy | clean
SHELL := /bin/bash
.SHELLFLAGS := -euo pipefail -c

JOBS ?= 2
BUILD_DIR ?= build
BUILD_TYPE ?= Release
FUZZ_SECONDS ?= 30
CLANG_FORMAT ?= $(shell command -v clang-format-14 || command -v clang-format || echo clang-format)
CLANG_TIDY ?= $(shell command -v clang-tidy-14 || command -v clang-tidy || echo clang-tidy)
RUN_CLANG_TIDY ?= $(shell command -v run-clang-tidy-14 || command -v run-clang-tidy || true)

# The source folders that exist (bench/ and examples/ arrive later).
FORMAT_DIRS := $(wildcard include src app tests bench examples python)
FORMAT_FILES = $(shell find $(FORMAT_DIRS) -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' -o -name '*.cc' \) -not -path 'tests/fuzz/corpus/*' 2>/dev/null | sort)
TIDY_FILES = $(shell find src -type f -name '*.cpp' 2>/dev/null | sort)

.PHONY: all demo test build deps fuzz format tidy clean

all: build

deps:
	scripts/install_deps.sh

build:
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE)
	cmake --build $(BUILD_DIR) -j$(JOBS)

# Sequential recipes (not prerequisites), so `make -j demo` still installs, builds, then runs.
demo:
	scripts/install_deps.sh
	cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
	cmake --build build -j$(JOBS)
	scripts/demo.sh

test:
	scripts/install_deps.sh
	JOBS=$(JOBS) FUZZ_SECONDS=$(FUZZ_SECONDS) scripts/test.sh

fuzz:
	JOBS=$(JOBS) scripts/run_fuzzers.sh $(FUZZ_SECONDS)

format:
	$(CLANG_FORMAT) -i --style=file $(FORMAT_FILES)

# Optional: clang-tidy (.clang-tidy) over src/, using the build's compile_commands.json.
tidy:
	@if [[ ! -f $(BUILD_DIR)/compile_commands.json ]]; then \
	  cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE); fi
	@if [[ -n "$(RUN_CLANG_TIDY)" ]]; then \
	  $(RUN_CLANG_TIDY) -quiet -j $(JOBS) -clang-tidy-binary $(CLANG_TIDY) -p $(BUILD_DIR) $(TIDY_FILES); \
	else \
	  $(CLANG_TIDY) --quiet -p $(BUILD_DIR) $(TIDY_FILES); fi

clean:
	rm -rf build build-asan build-fuzz build-fuzzhelper
