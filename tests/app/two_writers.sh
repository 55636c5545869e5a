#!/usr/bin/env bash
# Two processes sweeping different points into the same database at the same time: neither
# loses the other's records (the lock), and the file is a valid database throughout.
set -eu
bin=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo '{"name": "a", "grid": {"I": [0.3, 0.5], "K": [1e-3]}, "run": {"N": 200, "strain": 1}}' >"$work/a.json"
echo '{"name": "b", "grid": {"I": [0.4, 0.6], "K": [1e-3]}, "run": {"N": 200, "strain": 1}}' >"$work/b.json"
"$bin" sweep "$work/a.json" --threads 1 --db "$work/db.json" 2>/dev/null &
pa=$!
"$bin" sweep "$work/b.json" --threads 1 --db "$work/db.json" 2>/dev/null &
pb=$!
wait "$pa"
wait "$pb"
python3 - "$work/db.json" <<'PY'
import json, sys
recs = json.load(open(sys.argv[1]))["records"]
Is = sorted(r["parameters"]["I"] for r in recs.values())
assert Is == [0.3, 0.4, 0.5, 0.6] and all(r["status"] == "completed" for r in recs.values()), Is
print("two_writers: 4 records from 2 concurrent processes, none lost")
PY
