#!/usr/bin/env bash
# Runs `omnidwa trials` on every scenario given and prints the suite table
# (tools/suite_table.py: successes, collisions, Wilson bound, min clearance, heading, tilt,
# Agile planning-time p99). Needs a built tree (scripts/test.sh or scripts/demo.sh first).
#   scripts/suite.sh OUT_DIR SCENARIO.yaml... [-- EXTRA omnidwa trials ARGS, e.g. --profile faithful]
# Environment: N (trials per scenario, default 20), JOBS (default 2), BUILD_DIR (default build).
# The table goes to stdout and OUT_DIR/table.md.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
[[ $# -ge 2 ]] || { sed -n 2,8p "$0" >&2; exit 2; }
out="$1"; shift
files=() extra=()
while [[ $# -gt 0 ]]; do
  if [[ "$1" == -- ]]; then shift; extra=("$@"); break; fi
  files+=("$1"); shift
done
omnidwa="${BUILD_DIR:-build}/bin/omnidwa"
[[ -x "${omnidwa}" ]] || { echo "suite.sh: ${omnidwa} not found (build first)" >&2; exit 1; }
dirs=()
for f in "${files[@]}"; do
  d="${out}/$(basename "$(dirname "${f}")")/$(basename "${f}" .yaml)"
  rm -rf "${d}"
  "${omnidwa}" trials "${f}" -n "${N:-20}" -j "${JOBS:-2}" --out "${d}" "${extra[@]}" > /dev/null
  dirs+=("${d}")
done
/usr/bin/python3 tools/suite_table.py "${dirs[@]}" | tee "${out}/table.md"
