#!/usr/bin/env bash
# Issue 20: the calibration study of the faithful mode. Which setting the paper does not state
# explains why its E6 success rates (Agile w_clear 1, 2, 5 x w_head 0, 30) and its E5 slot-gap
# outcomes (w_head 30, 10, 5) do not reproduce with our values? One factor at a time away from
# the faithful baseline (`--profile faithful` on the shipped scenario files):
#
#   E6 (scenarios/paper/e6_offcentre.yaml, e6_centred.yaml; N trials per set, --no-logs):
#     base          the faithful profile on the shipped files (O_u voxel 0.1 m, r_field 2 m,
#                   camera 80 x 60 px to 5 m, angular limits 1 rad/s and 1.5 rad/s^2, 1 s / 10 poses)
#     ou_voxel_V    perception.unknown.voxel_size_m = V (0.2, 0.3, 0.4)
#     rfield_R      planner.field_radius_m = R (0.5, 1, 3)
#     cam_WxH       perception.camera_params.width_px / height_px (40 x 30, 160 x 120)
#     range_R       perception.camera_params.max_range_m = R (3, 8)
#     ang_K         the vehicle's angular velocity and acceleration limits x K (0.5, 2): a copy
#                   of vehicles/omnicopter.yaml written to OUT/vehicles/
#     horizon_H     planner.horizon_s = H with poses_per_rollout 10 H (0.5, 2; 2 s also
#                   map.local_radius_m 5.5, which its rollouts need)
#     poses_20      poses_per_rollout 20 at the 1 s horizon (the pose count alone)
#     and a second stage: ou_voxel_0.25, and ou_voxel_0.3 with rfield_1, ang_2, horizon_2
#   each with planner.weights.agile.clear in {1, 2, 5} x head in {0, 30} (the paper's grid).
#   O_u de-duplication against the static map does not apply: E6's static map is empty.
#
#   E5 gaps (scenarios/paper/e5_gaps_head{30,10,5}.yaml, N_GAPS trials each, with logs for the
#   gap passes): base (the shipped 2 s horizon), horizon_1 (the 1 s default), ang_2,
#   ang_2 + horizon_1, ang_0.5.
#
#   scripts/calibrate.sh [OUT]          (default results/calibration)
#   env: N (E6 trials per set, default 30), N_GAPS (default 10), JOBS (default 2),
#        BUILD_DIR (default build), CAL_ONLY (e6 or e5: one part only),
#        CAL_FACTORS (space-separated factor names: only these)
# Then: /usr/bin/python3 tools/calibration_table.py OUT  (the table, the plot, the verdicts).
# A set whose trials.json exists is not flown again (delete it to re-fly).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
out="${1:-results/calibration}"
n="${N:-30}"
n_gaps="${N_GAPS:-10}"
jobs="${JOBS:-2}"
omnidwa="${BUILD_DIR:-build}/bin/omnidwa"
only="${CAL_ONLY:-}"
[[ -x "${omnidwa}" ]] || { echo "calibrate: ${omnidwa} not found (build first, or set BUILD_DIR)" >&2; exit 1; }
mkdir -p "${out}/vehicles"
out=$(cd "${out}" && pwd)

# The vehicle with its angular limits scaled by K (velocity_max and acceleration_max entries 4-6).
vehicle_ang() {
  local k="$1" f="${out}/vehicles/omnicopter_ang${1}.yaml"
  /usr/bin/python3 - "vehicles/omnicopter.yaml" "${f}" "${k}" <<'EOF'
import re, sys
src, dst, k = sys.argv[1], sys.argv[2], float(sys.argv[3])
text = open(src).read()
def scale(m):
    vals = [float(v) for v in m.group(2).split(",")]
    assert len(vals) == 6, m.group(0)
    vals[3:] = [v * k for v in vals[3:]]
    return m.group(1) + "[" + ", ".join(repr(v) for v in vals) + "]"
text, n = re.subn(r"^(\s*(?:velocity_max|acceleration_max):\s*)\[([^\]]*)\]", scale, text, flags=re.M)
assert n == 2, "expected velocity_max and acceleration_max in " + src
open(dst, "w").write(f"# vehicles/omnicopter.yaml with the angular limits x {k} (scripts/calibrate.sh)\n" + text)
EOF
  echo "${f}"
}

declare -A sets
sets[base]=""
for v in 0.2 0.3 0.4; do sets[ou_voxel_${v}]="perception.unknown.voxel_size_m=${v}"; done
for r in 0.5 1 3; do sets[rfield_${r}]="planner.field_radius_m=${r}"; done
sets[cam_40x30]="perception.camera_params.width_px=40 perception.camera_params.height_px=30"
sets[cam_160x120]="perception.camera_params.width_px=160 perception.camera_params.height_px=120"
for r in 3 8; do sets[range_${r}]="perception.camera_params.max_range_m=${r}"; done
for k in 0.5 2; do sets[ang_${k}]="vehicle=$(vehicle_ang "${k}")"; done
sets[horizon_0.5]="planner.horizon_s=0.5 planner.poses_per_rollout=5"
sets[horizon_2]="planner.horizon_s=2 planner.poses_per_rollout=20 map.local_radius_m=5.5"  # the rollouts reach 4.1 m
sets[horizon_1]="planner.horizon_s=1 planner.poses_per_rollout=10"
sets[poses_20]="planner.poses_per_rollout=20"  # the pose count alone (1 s horizon)
sets[ang_2+horizon_1]="${sets[ang_2]} ${sets[horizon_1]}"
sets[ou_voxel_0.25]="perception.unknown.voxel_size_m=0.25"
# Second stage: the best single factor (O_u voxel 0.3 m) with each of the others that moved a
# rate (r_field) or might move w_head 30's (the angular limits, the horizon).
for g in rfield_1 ang_2 horizon_2; do sets[ou_voxel_0.3+${g}]="${sets[ou_voxel_0.3]} ${sets[${g}]}"; done
e6_factors=(base ou_voxel_0.2 ou_voxel_0.3 ou_voxel_0.4 rfield_0.5 rfield_1 rfield_3 cam_40x30 cam_160x120
            range_3 range_8 ang_0.5 ang_2 horizon_0.5 horizon_2 poses_20
            ou_voxel_0.25 ou_voxel_0.3+rfield_1 ou_voxel_0.3+ang_2 ou_voxel_0.3+horizon_2)
e5_factors=(base horizon_1 ang_2 ang_2+horizon_1 ang_0.5)
wanted() { [[ -z "${CAL_FACTORS:-}" ]] || [[ " ${CAL_FACTORS} " == *" $1 "* ]]; }

fly() {  # fly DIR SCENARIO N [omnidwa trials options...]: once (skipped when DIR/trials.json exists)
  local dir="$1" scen="$2" trials="$3"
  shift 3
  [[ -f "${dir}/trials.json" ]] && return 0
  echo "+ trials $(basename "${scen}") -n ${trials} $*" >&2
  "${omnidwa}" trials "${scen}" -n "${trials}" -j "${jobs}" --profile faithful --out "${dir}" "$@" >/dev/null
}

start=${SECONDS}
if [[ -z "${only}" || "${only}" == e6 ]]; then
  for f in "${e6_factors[@]}"; do
    wanted "${f}" || continue
    extra=()
    for kv in ${sets[${f}]}; do extra+=(--set "${kv}"); done
    for geo in offcentre centred; do
      for c in 1 2 5; do
        for h in 0 30; do
          fly "${out}/e6/${f}/${geo}_c${c}_h${h}" "scenarios/paper/e6_${geo}.yaml" "${n}" --no-logs \
            --set "name=e6_${geo}_${f}_c${c}_h${h}" --set "planner.weights.agile.clear=${c}" \
            --set "planner.weights.agile.head=${h}" "${extra[@]}"
        done
      done
    done
  done
fi
if [[ -z "${only}" || "${only}" == e5 ]]; then
  for f in "${e5_factors[@]}"; do
    wanted "${f}" || continue
    extra=()
    for kv in ${sets[${f}]}; do extra+=(--set "${kv}"); done
    for h in 30 10 5; do
      fly "${out}/e5/${f}/gaps_h${h}" "scenarios/paper/e5_gaps_head${h}.yaml" "${n_gaps}" \
        --set "name=e5_gaps_head${h}_${f}" "${extra[@]}"
    done
  done
fi
echo "calibrate: done in $(( SECONDS - start )) s -> ${out} (then: /usr/bin/python3 tools/calibration_table.py ${out})"
