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
