#!/bin/sh
# Regenerates the reference table in docs/scenarios.md from `omnidwa config --schema`
# (the ctest config.schema_matches_docs fails while they differ). Usage: scripts/update-config-docs.sh [OMNIDWA]
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
omnidwa=${1:-$root/build/bin/omnidwa}
doc=$root/docs/scenarios.md
table=$(mktemp)
"$omnidwa" config --schema > "$table"
/usr/bin/python3 - "$doc" "$table" <<'PY'
import sys
doc, table = sys.argv[1], open(sys.argv[2]).read()
begin, end = "<!-- BEGIN GENERATED: omnidwa config --schema -->\n", "<!-- END GENERATED -->"
s = open(doc).read()
b, e = s.index(begin) + len(begin), s.index(end)
open(doc, "w").write(s[:b] + table + s[e:])
PY
rm -f "$table"
echo "updated $doc"
