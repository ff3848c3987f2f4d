#!/usr/bin/env bash
# The README's test command: installs what is missing, builds everything and
# runs every test. Three builds:
#   dev   optimised, with the AVR firmware and the benchmarks compiled;
#         all GoogleTest suites and process-level tests (ctest)
#   fuzz  clang + libFuzzer: a short run of every fuzz target
#   asan  GCC with AddressSanitizer + UndefinedBehaviorSanitizer: the tests again
# Exits non-zero at the first failure.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh

# ccache: a machine that ran the tests before recompiles only what changed.
# Keyed on paths relative to the checkout, so a fresh clone elsewhere hits
# the cache too; the sloppiness lets it cache the suites' precompiled header
# (tests/CMakeLists.txt), which is rebuilt, hence new, in every clone.
if command -v ccache >/dev/null; then
  export CMAKE_C_COMPILER_LAUNCHER=ccache CMAKE_CXX_COMPILER_LAUNCHER=ccache
  export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
  export CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
fi

step() { printf '\n=== %s ===\n' "$*"; }

step "dev build"
cmake --preset dev
cmake --build --preset dev
step "dev tests"
ctest --preset dev

step "fuzz build"
cmake --preset fuzz
cmake --build --preset fuzz
step "fuzz smoke run"
scripts/fuzz-smoke.sh build/fuzz

step "asan+ubsan build"
cmake --preset asan
cmake --build --preset asan
step "asan+ubsan tests"
ctest --preset asan
