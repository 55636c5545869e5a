#!/usr/bin/env bash
# `grainflow run` with stderr not a terminal: before it starts, the predicted particle-steps of
# the preparation and of the shear; after its first steps, the wall time predicted at their
# rate; then plain progress lines with an ETA every --progress-interval (30 s by default). A
# sweep says the same prediction and first-steps rate for each job.
. "$(dirname "$0")/common.sh"

# the default preparation, FIRE, names its steps (8 strain units, about 4 s: at least 2 progress lines at 0.5 s with room for a faster machine)
"$bin" run --N 1000 --I 0.1 --strain 8 --threads 1 --progress-interval 0.5 --out "$work/r.json" 2>"$work/err"
rc=$?
[ "$rc" -eq 0 ] || { say FAIL "run -> rc=$rc: $(cat "$work/err")"; fail=1; }
first=$(head -1 "$work/err")
if printf '%s' "$first" | grep -Eq "^grainflow: predicted [0-9.e+]+ particle-steps of preparation \([0-9]+ fire steps\) and [0-9.e+]+ of shear \([0-9]+ steps\)$"; then
  say ok "first line: $first"
else
  say FAIL "the first line is not the prediction: [$first]"
  fail=1
fi
rate=$(grep -c "particle-steps/s over the first .* s: predicted wall time" "$work/err")
[ "$rate" -eq 1 ] && say ok "$(grep "over the first" "$work/err")" ||
  { say FAIL "$rate first-steps predictions"; fail=1; }
# the prediction comes before any progress line
if [ "$(grep -n "over the first" "$work/err" | cut -d: -f1)" -gt "$(grep -n "ETA" "$work/err" | head -1 | cut -d: -f1)" ] 2>/dev/null; then
  say FAIL "a progress line came before the first-steps prediction"
  fail=1
fi
prep=$(grep -c "^grainflow: preparing: [0-9]* of about [0-9]* fire steps; .* so far, ETA " "$work/err")
shear=$(grep -c "^grainflow: shearing: [0-9]*% ([0-9]* of [0-9]* steps); .* so far, ETA " "$work/err")
if [ $((prep + shear)) -ge 2 ] && [ "$shear" -ge 1 ]; then
  say ok "$prep progress lines while preparing, $shear while shearing, e.g. $(grep "shearing:" "$work/err" | tail -1)"
else
  say FAIL "progress lines: $prep preparing, $shear shearing"
  fail=1
fi
grep -q $'\r' "$work/err" && { say FAIL "a live (carriage-return) line although stderr is a file"; fail=1; }
# --quiet: no progress at all (a warning about the result itself is still printed)
"$bin" run --quiet --N 200 --I 0.3 --strain 0.5 --threads 1 --out "$work/q.json" 2>"$work/qerr"
grep -v "^grainflow: warning: " "$work/qerr" >"$work/qerr.progress" || true
[ -s "$work/qerr.progress" ] && { say FAIL "--quiet printed: $(cat "$work/qerr.progress")"; fail=1; }
# a bad interval is refused, nothing written
msg=$("$bin" run --N 200 --progress-interval 0 --out "$work/x.json" 2>&1 >/dev/null)
[ $? -eq 2 ] && printf '%s' "$msg" | grep -q -- "--progress-interval" && [ ! -e "$work/x.json" ] ||
  { say FAIL "--progress-interval 0 -> [$msg]"; fail=1; }

# a sweep job: its prediction when it starts, its first steps' rate while it runs. The scheduler
# looks once a second, and the rate needs a second of steps after the first look, so the job must
# outlast about 2 s on the fastest machine: 12 strain units are about 6 s at 3e7 particle-steps/s
# (4 strain units, 2 s, failed on CI)
echo '{"name": "p", "grid": {"I": [0.1], "K": [1e-3]}, "run": {"N": 1000, "strain": 12}}' >"$work/spec.json"
"$bin" sweep "$work/spec.json" --threads 1 --db "$work/db.gfdb" 2>"$work/serr" || { say FAIL "sweep"; fail=1; }
grep -q "^grainflow sweep: starting I=0.1 K=0.001 N=1000 seed=1 on 1 thread(s): predicted [0-9.e+]* particle-steps of preparation" "$work/serr" &&
  grep -q "^grainflow sweep: I=0.1 K=0.001 N=1000 seed=1: [0-9.e+]* particle-steps/s over the first" "$work/serr" &&
  say ok "sweep job: $(grep "over the first" "$work/serr")" ||
  { say FAIL "sweep job lines: $(cat "$work/serr")"; fail=1; }

[ "$fail" -eq 0 ] && echo "run progress: predictions and ETA lines as documented"
exit $fail
