#!/usr/bin/env bash
# Fresh Debian 12 -> the main job, as root (or a sudo user), from any directory:
#   installs missing Debian packages, configures a Release build in build/ (Ninja), builds,
#   then runs `omnidwa run "$@"` (default scenario when no argument) if the CLI has it,
#   else builds the default world and prints its map statistics.
#   JOBS=N overrides the build parallelism (default 2).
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

omnidwa=build/bin/omnidwa
# CLI11 answers `omnidwa run --help` with the top-level help (exit 0) when `run` does not
# exist, so also require the help to be the `run` sub-command's own usage line.
if help=$("${omnidwa}" run --help 2>&1) && grep -qE '^Usage: [^ ]+ run( |$)' <<<"${help}"; then
  stage "4/4 main job: ${omnidwa} run $*"
  "${omnidwa}" run "$@"
else
  if [[ $# -gt 0 ]]; then
    echo "demo.sh: this build has no 'run' sub-command; ignoring arguments: $*" >&2
  fi
  stage "4/4 main job: default world -> map statistics"
  mkdir -p build/worlds
  echo "+ ${omnidwa} make-world default --out build/worlds/default.stl"
  "${omnidwa}" make-world default --out build/worlds/default.stl
  echo "+ ${omnidwa} map-stats build/worlds/default.stl"
  "${omnidwa}" map-stats build/worlds/default.stl
fi

stage "demo.sh: done"
