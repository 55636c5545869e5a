#!/usr/bin/env bash
# Bad input to `grainflow run`: a one-line error naming the flag, exit status 2, no output file.
set -u
bin=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
check() {  # expected-flag-in-message, then the arguments
  local flag=$1
  shift
  local out="$work/out.json"
  rm -f "$out"
  local msg
  msg=$("$bin" run --quiet --out "$out" "$@" 2>&1 >/dev/null)
  local rc=$?
  local lines
  lines=$(printf '%s\n' "$msg" | grep -c .)
  if [ "$rc" -ne 2 ] || [ "$lines" -ne 1 ] || ! printf '%s' "$msg" | grep -q -- "$flag" || [ -e "$out" ]; then
    echo "FAIL: run $* -> rc=$rc lines=$lines msg=[$msg] output-exists=$([ -e "$out" ] && echo yes || echo no)"
    fail=1
  else
    echo "ok: $* -> $msg"
  fi
}
check "--I" --I 0
check "--I" --I -1
check "--K" --K 0
check "--K" --K -1e-3
# outside the dense, rigid regime: refused with the physical reason (docs/robustness.md)
check "--I: must be at most 1 (got 1.5): above it the shear time" --I 1.5
check "--damping: one damping coefficient for all pairs overdamps" --damping single --polydispersity 0.9
check "--damping: must be per-pair or single" --damping sometimes
check "--grain-body: must be disk or sphere" --grain-body cube
check "--size-law: must be diameter or area" --size-law volume
check "--preparation: must be \"compression\" or \"fire\"" --preparation quench
check "--dashpot: must be clipped or unclipped" --dashpot sticky
check "--tangential-damping: must be in" --tangential-damping 1.5
check "--rolling-friction: must be in" --rolling-friction -0.1
check "--rolling-friction: needs --mu > 0" --rolling-friction 0.1 --mu 0
check "--I" --I 10
check "--K: must be at most 0.01 (got 0.1): softer grains leave the rigid limit" --K 0.1
check "--K: with --I 0.9: t_c gammadot = I sqrt(K) = 0.09" --I 0.9 --K 1e-2
check "--N" --N 1
check "--strain" --strain 0
check "--strain" --strain -2
check "--frobnicate" --frobnicate 3
check "--out-not-a-flag" --N 100 --out-not-a-flag 1
# an output path that cannot be written
msg=$("$bin" run --quiet --N 100 --strain 0.1 --out /nonexistent-dir/x.json 2>&1 >/dev/null)
rc=$?
if [ "$rc" -ne 2 ] || ! printf '%s' "$msg" | grep -q -- "--out"; then
  echo "FAIL: unwritable --out -> rc=$rc msg=[$msg]"
  fail=1
else
  echo "ok: unwritable --out -> $msg"
fi
# a packing made for other parameters is refused, naming both parameter sets
"$bin" run --quiet --N 200 --I 0.3 --strain 0.2 --prepared-out "$work/pack.json" --out "$work/first.json" || fail=1
msg=$("$bin" run --quiet --N 200 --K 1e-4 --I 0.3 --strain 0.2 --prepared-in "$work/pack.json" --out "$work/x.json" 2>&1 >/dev/null)
rc=$?
if [ "$rc" -ne 2 ] || ! printf '%s' "$msg" | grep -q -- "--prepared-in" || [ -e "$work/x.json" ]; then
  echo "FAIL: mismatched packing -> rc=$rc msg=[$msg]"
  fail=1
else
  echo "ok: mismatched packing -> $msg"
fi
"$bin" run --quiet --N 200 --I 0.3 --strain 0.2 --prepared-in "$work/pack.json" --out "$work/second.json" || {
  echo "FAIL: a matching packing was not reused"
  fail=1
}
[ "$fail" -eq 0 ] && echo "cli bad input: all refused as documented"
exit $fail
