#!/usr/bin/env bash
# The paper's experiments (section III), one command, from any directory, as root (or a sudo
# user) on Debian 12: installs missing packages, configures and builds build/ (the same steps
# as scripts/test.sh), then runs
#   E1  omnidwa bench --json            -> results/paper/bench.json   (skipped if no `bench`)
#   E2  omnidwa trials  e2_*.yaml        -> results/paper/e2/NAME/
#   E3  omnidwa sweep   e3_weight_tuning -> results/paper/e3/sweep.json
#   E4  omnidwa trials  e4_dense_path    -> results/paper/e4/
#   E5  omnidwa trials  e5_*.yaml        -> results/paper/e5/NAME/
# and `omnidwa report results/paper` (report.md: paper vs ours, plots/*.png).
# E6 and E7 (Agile mode, evasion) are not part of this suite yet: report.md says "not run".
#
# Size (PAPER_SIZE):
#   small (default)  finishes in < 30 min on 2 cores (measured: ~12 min): 5 trials per E2
#                    configuration, an 81-configuration E3 grid with 1 trial each, 5 E4
#                    trials, 4 trials per E5 scenario (2 per gap scenario), the bench with 3
#                    repeats.
#   full             the statistics the paper's figures deserve (hours on 2 cores; shard E3
#                    across machines instead, docs/experiments.md): 20 trials per E2
#                    configuration, a 625-configuration E3 grid with 3 trials each, 20 E4 and
#                    10 E5 trials, the bench with 10 repeats.
# Environment: JOBS (parallel trials and build jobs, default 2), PAPER_OUT (default
# results/paper; emptied first), BUILD_DIR (default build), PAPER_SKIP_BUILD=1 (use the
# existing BUILD_DIR/bin/omnidwa as it is).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
jobs="${JOBS:-2}"
size="${PAPER_SIZE:-small}"
out="${PAPER_OUT:-results/paper}"
build="${BUILD_DIR:-build}"
stage() { printf '\n==== %s ====\n' "$*"; }
run() { echo "+ $*" >&2; "$@"; }

case "${size}" in
  small)
    n_e2=5 n_e3=1 n_e4=5 n_e5=4 n_gaps=2 bench_repeats=3
    grid='goal=20:60:20,head=10:50:20,path=10:30:10,look=5:15:5' ;;
  full)
    n_e2=20 n_e3=3 n_e4=20 n_e5=10 n_gaps=10 bench_repeats=10
    grid='goal=10:50:10,head=0:40:10,path=0:40:10,look=0:40:10' ;;
  *) echo "paper.sh: PAPER_SIZE must be small or full, got '${size}'" >&2; exit 2 ;;
esac

if [[ "${PAPER_SKIP_BUILD:-0}" != 1 ]]; then
  stage "build 1/3 Debian packages (scripts/install-deps.sh)"
  bash scripts/install-deps.sh
  stage "build 2/3 configure: ${build}/ (Release, Ninja)"
  cmake -S . -B "${build}" -G Ninja -DCMAKE_BUILD_TYPE=Release
  stage "build 3/3 build (-j${jobs})"
  cmake --build "${build}" -j "${jobs}"
fi
omnidwa="${build}/bin/omnidwa"
[[ -x "${omnidwa}" ]] || { echo "paper.sh: ${omnidwa} not found (build first, or unset PAPER_SKIP_BUILD)" >&2; exit 1; }

start=$(date +%s)
rm -rf "${out}"
mkdir -p "${out}"
echo "paper.sh: size ${size}, ${jobs} job(s), results in ${out}" | tee "${out}/paper_sh.txt"

# CLI11 answers `omnidwa X --help` with the top-level help (exit 0) when X does not exist, so
# also require the sub-command's own usage line (as scripts/demo.sh does).
has_command() { local h; h=$("${omnidwa}" "$1" --help 2>&1) && grep -qE "^Usage: [^ ]+ $1( |$)" <<<"${h}"; }

stage "E1 computational performance (omnidwa bench)"
if has_command bench; then
  if run "${omnidwa}" bench --json --repeats "${bench_repeats}" > "${out}/bench.json.tmp"; then
    mv "${out}/bench.json.tmp" "${out}/bench.json"
  else
    rm -f "${out}/bench.json.tmp"
    echo "paper.sh: omnidwa bench failed: E1 is reported as not run" >&2
  fi
else
  echo "paper.sh: this build has no 'bench' sub-command: E1 is reported as not run"
fi

stage "E2 velocity sampling evaluation (${n_e2} trials per configuration)"
for f in scenarios/paper/e2_*.yaml; do
  run "${omnidwa}" trials "${f}" -n "${n_e2}" -j "${jobs}" --out "${out}/e2/$(basename "${f}" .yaml)"
done

stage "E3 weight tuning (grid ${grid}, ${n_e3} trial(s) per configuration)"
run "${omnidwa}" sweep scenarios/paper/e3_weight_tuning.yaml --grid "${grid}" -n "${n_e3}" -j "${jobs}" \
  --grading baseline --out "${out}/e3/sweep.json"

stage "E4 dense-waypoint path following (${n_e4} trials)"
run "${omnidwa}" trials scenarios/paper/e4_dense_path.yaml -n "${n_e4}" -j "${jobs}" --out "${out}/e4"

stage "E5 static obstacle avoidance"
for f in scenarios/paper/e5_*.yaml; do
  n="${n_e5}"
  [[ "${f}" == *gaps* ]] && n="${n_gaps}"
  run "${omnidwa}" trials "${f}" -n "${n}" -j "${jobs}" --out "${out}/e5/$(basename "${f}" .yaml)"
done

stage "report (omnidwa report ${out})"
run "${omnidwa}" report "${out}"

elapsed=$(( $(date +%s) - start ))
echo "paper.sh: experiments and report took $(( elapsed / 60 )) min $(( elapsed % 60 )) s" | tee -a "${out}/paper_sh.txt"
stage "paper.sh: done: ${out}/report.md"
