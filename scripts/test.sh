#!/usr/bin/env bash
# Fresh Debian 12 -> tested tree, as root (or a sudo user), from any directory:
#   installs missing Debian packages, configures a Release build in build/ (Ninja), builds,
#   runs the whole test suite. Extra arguments go to ctest, e.g. scripts/test.sh -R Geometry
#   JOBS=N overrides the build/test parallelism (default 2).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
jobs="${JOBS:-2}"
stage() { printf '\n==== %s ====\n' "$*"; }

stage "1/4 Debian packages (scripts/install-deps.sh)"
bash scripts/install-deps.sh

stage "2/4 configure: build/ (Release, Ninja)"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release

stage "3/4 build (-j${jobs})"
cmake --build build -j "${jobs}"

stage "4/4 tests: ctest --test-dir build -j${jobs} $*"
ctest --test-dir build --output-on-failure -j "${jobs}" "$@"

stage "test.sh: all tests passed"
