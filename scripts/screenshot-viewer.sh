#!/usr/bin/env bash
# Makes docs/images/viewer.png, the README's picture of `omnidwa view`: the default flight
# (scenarios/default.yaml, flown with log.rollouts = 8), its replay page opened by headless
# Chromium at the cycle where the planner detours around the first pillar (the cycle with the
# most rejected rollouts, counts.rejected_static, before x = 5 m), the view following the vehicle.
# Usage: scripts/screenshot-viewer.sh [OMNIDWA] (default build/bin/omnidwa). Needs chromium.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
omnidwa=${1:-$root/build/bin/omnidwa}
out=$root/docs/images/viewer.png
command -v chromium >/dev/null || { echo "screenshot-viewer: chromium not found (scripts/install-deps.sh installs it)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$omnidwa" run "$root/scenarios/default.yaml" --set log.rollouts=8 --out "$work/run" --no-cache >/dev/null
"$omnidwa" view "$work/run" --out "$work/view.html"
cycle=$(/usr/bin/python3 - "$work/run/log.jsonl" <<'PY'
import json, sys
cycles = [r for r in (json.loads(l) for l in open(sys.argv[1])) if "transition" not in r]
first_pillar = [(r["counts"]["rejected_static"], i) for i, r in enumerate(cycles) if "counts" in r and r["pose"]["p"][0] < 5.0]
print(max(first_pillar)[1])
PY
)
mkdir -p "$(dirname "$out")"
chromium --headless --no-sandbox --enable-unsafe-swiftshader --window-size=1400,1000 --hide-scrollbars \
  --virtual-time-budget=5000 --user-data-dir="$work/profile" --screenshot="$out" \
  "file://$work/view.html#cycle=$cycle&follow=1" >/dev/null 2>&1
echo "screenshot-viewer: wrote $out (cycle $cycle of the default flight)"
