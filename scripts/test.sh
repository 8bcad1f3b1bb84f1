#!/usr/bin/env bash
# Fresh Debian 12 -> tested tree, as root (or a sudo user), from any directory:
#   installs missing Debian packages, configures a Release build in build/ (Ninja), builds,
#   runs the whole test suite. Extra arguments go to ctest, e.g. scripts/test.sh -R Geometry
#   JOBS=N overrides the build/test parallelism (default 2).
#   scripts/test.sh --ros [ctest args]: also the ROS 1 nodes and their rostests
#   (install-deps.sh --ros, -DOMNIDWA_BUILD_ROS=ON; docs/ros.md).
#   OMNIDWA_FUZZ_SECONDS=N adds a last stage: every libFuzzer target for N s under ASan + UBSan
#   (scripts/fuzz.sh; clang from install-deps.sh --fuzz; its own build in build-fuzz/);
#   OMNIDWA_FUZZ_TARGETS="fuzz_mesh_loader fuzz_vehicle_yaml fuzz_cloud_threat" limits it to
#   those (they need only omnidwa::core and ::io: a much smaller clang build).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
jobs="${JOBS:-2}"
stage() { printf '\n==== %s ====\n' "$*"; }

ros=OFF
if [[ "${1:-}" == --ros ]]; then ros=ON; shift; fi
fuzz_seconds="${OMNIDWA_FUZZ_SECONDS:-0}"
deps=()
[[ "${fuzz_seconds}" != 0 ]] && deps+=(--fuzz)
[[ "${ros}" == ON ]] && deps+=(--ros)
stage "1/4 Debian packages (scripts/install-deps.sh ${deps[*]})"
bash scripts/install-deps.sh "${deps[@]}"

stage "2/4 configure: build/ (Release, Ninja, OMNIDWA_BUILD_ROS=${ros})"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DOMNIDWA_BUILD_ROS="${ros}"

stage "3/4 build (-j${jobs})"
cmake --build build -j "${jobs}"

stage "4/4 tests: ctest --test-dir build -j${jobs} $*"
ctest --test-dir build --output-on-failure -j "${jobs}" "$@"

if [[ "${fuzz_seconds}" != 0 ]]; then
  stage "fuzz: each target ${fuzz_seconds} s (scripts/fuzz.sh)"
  # shellcheck disable=SC2086  # OMNIDWA_FUZZ_TARGETS: a space-separated subset (default: all)
  FUZZ_JOBS="${jobs}" bash scripts/fuzz.sh "${fuzz_seconds}" ${OMNIDWA_FUZZ_TARGETS:-}
fi

stage "test.sh: all tests passed"
