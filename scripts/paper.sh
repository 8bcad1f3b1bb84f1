#!/usr/bin/env bash
# The paper's experiments (section III), one command, from any directory, as root (or a sudo
# user) on Debian 12: installs missing packages, configures and builds build/ (the same steps
# as scripts/test.sh), then runs
#   E1  omnidwa bench --json            -> results/paper/bench.json   (skipped if no `bench`)
#   E2  omnidwa trials  e2_*.yaml        -> results/paper/e2/NAME/
#   E3  omnidwa sweep   e3_weight_tuning -> results/paper/e3/sweep.json
#   E4  omnidwa trials  e4_dense_path    -> results/paper/e4/
#   E5  omnidwa trials  e5_*.yaml        -> results/paper/e5/NAME/
#   E6  omnidwa trials  e6_offcentre, e6_centred as shipped (Agile w_clear 0.1, w_head 0) and
#       variants with the paper's Agile weights w_clear 1, 2, 5 x w_head 30, 0 (III-E), our
#       w_clear 0.2, 0.5 (w_head 0) and 0.1 (w_head 30), and off-centre w_face 2, 30
#       (variants: --set planner.weights.agile.KEY=VALUE --set name=NAME)
#                                        -> results/paper/e6/NAME/
#   E7  omnidwa trials  e7_*.yaml and e8_tracked_threat (beyond the paper: camera-tracked
#       threat)                          -> results/paper/e7/NAME/
# and `omnidwa report results/paper` (report.md: paper vs ours, plots/*.png).
# Every reproduction run uses `--profile faithful` (sim/profiles.hpp: the paper's mechanisms
# wherever round 2 added a safety option: O_u by TTL, no tilt envelope, no braking rule, no
# threat memory, the paper's facing rule, the dynamic-window brake, no stall recovery), so the
# numbers stay those of the paper's system; E6 and E7 are also flown with the shipped defaults
# (NAME_defaults), beside them; the E5 gaps and the paper's E6 grid also with `--profile paper`
# (issue 20: the faithful profile plus the unstated settings that reproduce the paper best),
# side by side with the faithful numbers in report.md.
#
# Size (PAPER_SIZE). paper_sh.txt in the results folder records the stage times of every run.
#   small (default)  finishes in < 30 min on 2 cores: measured 7.3 min on 2026-12-15 with a
#                    fresh-root build running beside it (per-stage times in docs/experiments.md):
#                      E1  bench, 5 repeats
#                      E2  8 configurations x 20 trials
#                      E3  the 625-configuration grid x 1 trial
#                      E4  20 trials
#                      E5  10 trials per scenario (also per gap scenario)
#                      E6  22 sets: 30 trials per shipped scenario, 20 per weight variant,
#                          and the paper's 12 with the `paper` profile and with the shipped
#                          defaults, 30 trials each (E5 gaps too, 10 each)
#                      E7  20 trials per e7 scenario, 10 of e8
#   full             3 trials per E3 configuration (shard E3 across machines instead,
#                    docs/experiments.md), 50 trials per E2 configuration and of E4, 30 per E5
#                    scenario, 100 per shipped E6 scenario and 50 per weight variant, 50 per E7
#                    scenario and 30 of e8, the bench with 10 repeats (about 3x the small size).
# Environment: JOBS (parallel trials and build jobs, default 2), PAPER_OUT (default
# results/paper; emptied first), BUILD_DIR (default build), PAPER_SKIP_BUILD=1 (use the
# existing BUILD_DIR/bin/omnidwa as it is), PAPER_ONLY (comma-separated stages, e.g.
# PAPER_ONLY=e6,e7: run only these, replacing only their results in PAPER_OUT and keeping the
# others; the report covers everything PAPER_OUT holds).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
root="$(pwd)"
jobs="${JOBS:-2}"
size="${PAPER_SIZE:-small}"
out="${PAPER_OUT:-results/paper}"
build="${BUILD_DIR:-build}"
only="${PAPER_ONLY:-}"
all_stages="e1,e2,e3,e4,e5,e6,e7"
stage() { printf '\n==== %s ====\n' "$*"; }
run() { echo "+ $*" >&2; "$@"; }
faithful=(--profile faithful)

case "${size}" in
  small)
    n_e2=20 n_e3=1 n_e4=20 n_e5=10 n_gaps=10 bench_repeats=5 n_e6=30 n_e6_var=20 n_e7=20 n_e8=10
    grid='goal=10:50:10,head=0:40:10,path=0:40:10,look=0:40:10' ;;
  full)
    n_e2=50 n_e3=3 n_e4=50 n_e5=30 n_gaps=30 bench_repeats=10 n_e6=100 n_e6_var=50 n_e7=50 n_e8=30
    grid='goal=10:50:10,head=0:40:10,path=0:40:10,look=0:40:10' ;;
  *) echo "paper.sh: PAPER_SIZE must be small or full, got '${size}'" >&2; exit 2 ;;
esac
for s in ${only//,/ }; do
  [[ ",${all_stages}," == *",${s},"* ]] || { echo "paper.sh: PAPER_ONLY: unknown stage '${s}' (stages: ${all_stages})" >&2; exit 2; }
done
wants() { [[ -z "${only}" || ",${only}," == *",$1,"* ]]; }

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
if [[ -z "${only}" ]]; then
  rm -rf "${out}"
else  # replace only the selected stages' results (and the report)
  for s in ${only//,/ }; do
    if [[ "${s}" == e1 ]]; then rm -f "${out}/bench.json"; else rm -rf "${out:?}/${s}"; fi
  done
  rm -rf "${out}/plots" "${out}/report.md"
fi
mkdir -p "${out}"
echo "paper.sh: size ${size}, ${jobs} job(s), stages ${only:-${all_stages}}, results in ${out}" | tee -a "${out}/paper_sh.txt"

# Stage wall times, to paper_sh.txt.
t_stage=0 name_stage=""
end_stage() {
  if [[ -n "${name_stage}" ]]; then
    local e=$(( $(date +%s) - t_stage ))
    printf 'paper.sh: stage %-6s %2d min %2d s\n' "${name_stage}" $(( e / 60 )) $(( e % 60 )) | tee -a "${out}/paper_sh.txt"
  fi
  name_stage=""
}
begin_stage() { end_stage; name_stage="$1"; t_stage=$(date +%s); shift; stage "$@"; }

# CLI11 answers `omnidwa X --help` with the top-level help (exit 0) when X does not exist, so
# also require the sub-command's own usage line (as scripts/demo.sh does).
has_command() { local h; h=$("${omnidwa}" "$1" --help 2>&1) && grep -qE "^Usage: [^ ]+ $1( |$)" <<<"${h}"; }

if wants e1; then
  begin_stage E1 "E1 computational performance (omnidwa bench)"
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
fi

if wants e2; then
  begin_stage E2 "E2 velocity sampling evaluation (${n_e2} trials per configuration)"
  for f in scenarios/paper/e2_*.yaml; do
    run "${omnidwa}" trials "${f}" -n "${n_e2}" -j "${jobs}" "${faithful[@]}" --out "${out}/e2/$(basename "${f}" .yaml)"
  done
fi

if wants e3; then
  begin_stage E3 "E3 weight tuning (grid ${grid}, ${n_e3} trial(s) per configuration)"
  run "${omnidwa}" sweep scenarios/paper/e3_weight_tuning.yaml --grid "${grid}" -n "${n_e3}" -j "${jobs}" "${faithful[@]}" \
    --grading baseline --out "${out}/e3/sweep.json"
fi

if wants e4; then
  begin_stage E4 "E4 dense-waypoint path following (${n_e4} trials)"
  run "${omnidwa}" trials scenarios/paper/e4_dense_path.yaml -n "${n_e4}" -j "${jobs}" "${faithful[@]}" --out "${out}/e4"
fi

if wants e5; then
  begin_stage E5 "E5 static obstacle avoidance"
  for f in scenarios/paper/e5_*.yaml; do
    n="${n_e5}"
    [[ "${f}" == *gaps* ]] && n="${n_gaps}"
    run "${omnidwa}" trials "${f}" -n "${n}" -j "${jobs}" "${faithful[@]}" --out "${out}/e5/$(basename "${f}" .yaml)"
    if [[ "${f}" == *gaps* ]]; then  # and with the `paper` profile (issue 20) and the shipped defaults
      b="$(basename "${f}" .yaml)"
      run "${omnidwa}" trials "${f}" -n "${n}" -j "${jobs}" --profile paper --set "name=${b}_paper" --out "${out}/e5/${b}_paper"
      run "${omnidwa}" trials "${f}" -n "${n}" -j "${jobs}" --set "name=${b}_defaults" --out "${out}/e5/${b}_defaults"
    fi
  done
fi

e6_trials() {  # e6_trials FILE N [--set KEY=VALUE]...: the trials of FILE into e6/NAME (NAME: the scenario's)
  local f="$1" n="$2"
  shift 2
  run "${omnidwa}" trials "${f}" -n "${n}" -j "${jobs}" "${faithful[@]}" --out "${out}/e6/$(basename "${f}" .yaml)" "$@"
}
# e6_run N SRC NAME KEY=VALUE...: the trials of SRC named NAME with its Agile weights KEY (goal,
# path, head, look, clear, face) set to VALUE (`--set planner.weights.agile.KEY=VALUE`), into
# e6/NAME. The same trials as `omnidwa sweep SRC --grid agile.KEY=VALUE,...` with the same seed
# (same starts, same draws).
e6_run() {
  local n="$1" src="$2" name="$3" kv
  shift 3
  local sets=(--set "name=${name}")
  for kv in "$@"; do sets+=(--set "planner.weights.agile.${kv}"); done
  run "${omnidwa}" trials "${src}" -n "${n}" -j "${jobs}" "${e6_profile[@]}" --out "${out}/e6/${name}" "${sets[@]}"
}
e6_profile=("${faithful[@]}")

if wants e6; then
  begin_stage E6 "E6 Agile mode, unknown box (${n_e6} trials per shipped scenario, ${n_e6_var} per weight variant)"
  for geo in offcentre centred; do
    src="scenarios/paper/e6_${geo}.yaml"
    e6_trials "${src}" "${n_e6}"  # as shipped: Agile w_clear 0.1, w_head 0
    # the same scenario with the shipped defaults (issue 13's safety options and recovery on)
    run "${omnidwa}" trials "${src}" -n "${n_e6}" -j "${jobs}" --set "name=e6_${geo}_defaults" --out "${out}/e6/e6_${geo}_defaults"
    for c in 1 2 5; do             # the paper's grid (III-E)
      for h in 30 0; do
        e6_run "${n_e6_var}" "${src}" "e6_${geo}_clear${c}_head${h}" "clear=${c}" "head=${h}"
      done
    done
    for c in 0.2 0.5; do           # ours: where between 0.1 and 1 success is lost
      e6_run "${n_e6_var}" "${src}" "e6_${geo}_clear${c}_head0" "clear=${c}" "head=0"
    done
    e6_run "${n_e6_var}" "${src}" "e6_${geo}_clear0.1_head30" "clear=0.1" "head=30"
    # The paper's grid again with the `paper` profile (issue 20: the faithful profile with the
    # unstated settings that reproduce the paper best; docs/experiments.md "Calibration").
    # And with the shipped defaults (no profile), for the same side-by-side table.
    for c in 1 2 5; do
      for h in 30 0; do
        e6_profile=(--profile paper)
        e6_run "${n_e6}" "${src}" "e6_${geo}_paper_clear${c}_head${h}" "clear=${c}" "head=${h}"
        e6_profile=()
        e6_run "${n_e6}" "${src}" "e6_${geo}_defaults_clear${c}_head${h}" "clear=${c}" "head=${h}"
      done
    done
    e6_profile=("${faithful[@]}")
  done
  for fc in 2 30; do               # the paper's w_face remark, at the shipped weights
    e6_run "${n_e6_var}" scenarios/paper/e6_offcentre.yaml "e6_offcentre_face${fc}" "face=${fc}"
  done
fi

if wants e7; then
  begin_stage E7 "E7 evasion (${n_e7} trials per scenario; e8 tracked threat: ${n_e8})"
  for f in scenarios/paper/e7_*.yaml; do
    b="$(basename "${f}" .yaml)"
    run "${omnidwa}" trials "${f}" -n "${n_e7}" -j "${jobs}" "${faithful[@]}" --out "${out}/e7/${b}"
    run "${omnidwa}" trials "${f}" -n "${n_e7}" -j "${jobs}" --set "name=${b}_defaults" --out "${out}/e7/${b}_defaults"
  done
  run "${omnidwa}" trials scenarios/paper/e8_tracked_threat.yaml -n "${n_e8}" -j "${jobs}" "${faithful[@]}" --out "${out}/e7/e8_tracked_threat"
  run "${omnidwa}" trials scenarios/paper/e8_tracked_threat.yaml -n "${n_e8}" -j "${jobs}" --set "name=e8_tracked_threat_defaults" --out "${out}/e7/e8_tracked_threat_defaults"
fi

begin_stage report "report (omnidwa report ${out})"
run "${omnidwa}" report "${out}"
end_stage

elapsed=$(( $(date +%s) - start ))
echo "paper.sh: experiments and report took $(( elapsed / 60 )) min $(( elapsed % 60 )) s" | tee -a "${out}/paper_sh.txt"
stage "paper.sh: done: ${out}/report.md"
