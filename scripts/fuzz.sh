#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang, ASan + UBSan) in build-fuzz/ and runs each for a
# fixed time on a copy of its seed corpus (fuzz/corpus/<name>/; the repo's seeds are never
# modified). Exit status 1 if any target found a crash, a sanitizer report, a leak, a timeout
# or an out-of-memory; the reproducer is in build-fuzz/artifacts/<name>/.
#   scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]     (default 60 s, every target)
#   NICE=19 scripts/fuzz.sh 900                          (a long run at low priority)
#   FUZZ_JOBS=N builds with N jobs (default 2). Reproduce: build-fuzz/bin/fuzz_X FILE
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
seconds="${1:-60}"
shift || true
all=(fuzz_mesh_loader fuzz_vehicle_yaml fuzz_scenario_yaml fuzz_sweep_json fuzz_cloud_threat)
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=("${all[@]}")
nice_cmd=(nice -n "${NICE:-0}")

launcher=()
command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DOMNIDWA_FUZZ=ON -DOMNIDWA_BUILD_TESTS=OFF -DOMNIDWA_BUILD_BENCH=OFF -DOMNIDWA_BUILD_APPS=OFF \
  "${launcher[@]}" >/dev/null
"${nice_cmd[@]}" cmake --build build-fuzz -j "${FUZZ_JOBS:-2}" --target "${targets[@]}"

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/fuzz/lsan.supp}"  # leaks inside assimp: not ours
failed=()
for t in "${targets[@]}"; do
  name="${t#fuzz_}"
  work="build-fuzz/corpus/${name}"
  artifacts="build-fuzz/artifacts/${name}/"
  mkdir -p "${work}" "${artifacts}"
  cp -n "fuzz/corpus/${name}/"* "${work}/" 2>/dev/null || true
  dict=()
  [[ -f "fuzz/${name}.dict" ]] && dict=(-dict="fuzz/${name}.dict")
  echo "==== fuzz ${t}: ${seconds} s (corpus ${work}, $(ls "${work}" | wc -l) inputs)"
  start=$(date +%s)
  if "${nice_cmd[@]}" "build-fuzz/bin/${t}" -max_total_time="${seconds}" -timeout=10 -rss_limit_mb=2048 \
      -malloc_limit_mb=1024 -max_len=65536 -print_final_stats=1 -artifact_prefix="${artifacts}" "${dict[@]}" \
      "${work}" 2> "build-fuzz/${name}.log"; then
    echo "     ok after $(( $(date +%s) - start )) s: $(grep -E '^stat::number_of_executed_units' "build-fuzz/${name}.log" | awk '{print $2}') runs, corpus $(ls "${work}" | wc -l)"
  else
    echo "     FAILED: see build-fuzz/${name}.log and ${artifacts}"; tail -n 30 "build-fuzz/${name}.log"
    failed+=("${t}")
  fi
done
if [[ ${#failed[@]} -gt 0 ]]; then echo "fuzz: findings in ${failed[*]}"; exit 1; fi
echo "fuzz: ${#targets[@]} target(s), ${seconds} s each, no findings"
