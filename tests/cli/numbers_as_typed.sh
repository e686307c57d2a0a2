#!/bin/sh
# numbers_as_typed.sh HARNESS DIR: every numeric option reads its text as typed (docs/reliability.md,
# "numbers as typed"): decimal only, the whole string, no whitespace, no overflow; a value is
# refused naming the option and why (exit 2), or used as written. Each case was accepted otherwise
# before: the seed 18446744073709551615 for '\n-1', 64 bodies for 0100 and 0x40, a seed saturated
# at 2^64 - 1, the rotation 1e308 degrees overflowing to inf radians.
h="$1"; d="$2"
failures=0
refused() {  # refused PATTERN ARGS...: exit 2 and a message matching PATTERN
  pattern="$1"; shift
  out=$("$h" "$@" 2>&1); rc=$?
  if [ "$rc" -ne 2 ] || ! printf '%s\n' "$out" | grep -Eq -- "$pattern"; then
    echo "FAIL: harness $* gave exit $rc, expected 2 and /$pattern/:"; printf '%s\n' "$out"
    failures=$((failures + 1))
  fi
}
nl=$(printf '\nx'); nl=${nl%x}
refused "--seed: '\\\\n-1' holds whitespace" triaxial --seed "${nl}-1"
refused "--stop-at-step: '\\\\n-1' holds whitespace" triaxial --stop-at-step "${nl}-1"
refused "--seed: '\\\\r5' holds whitespace" triaxial --seed "$(printf '\r5')"
refused "--seed: '\\\\v5' holds whitespace" triaxial --seed "$(printf '\0135')"
refused "--strain: ' 0.1' holds whitespace" triaxial --strain " 0.1"
refused "--seed: '18446744073709551616' is beyond the largest unsigned 64-bit integer" triaxial --seed 18446744073709551616
refused "--particles: '0x40' is not a decimal integer" triaxial --particles 0x40
refused "--strain: '0x1p-3' is not a decimal number" triaxial --strain 0x1p-3
refused "--strain: '1e400' is beyond the largest double" triaxial --strain 1e400
refused "--dt: '1e-400' is not zero but below the smallest positive double" twoparticle --dt 1e-400
refused "--particles: '1e2' is not a decimal integer" triaxial --particles 1e2
refused "--rotate-upper angle = 1e\\+308 is out of range; valid range is \\[-360, 360\\] degrees" twoparticle --rotate-upper y:1e308
refused "--rotate-upper = 'y: 90': ' 90' holds whitespace" twoparticle --rotate-upper "y: 90"
refused "--a = '0.5,0x1p-2,6e-3': '0x1p-2' is not a decimal number" collide --a 0.5,0x1p-2,6e-3
# Leading zeros are decimal: 0100 bodies are 100, seed 010 is 10 (run.json records what was used).
rm -rf "$d"
"$h" triaxial --boundary walls --particles 0100 --seed 010 --strain 0.004 --max-stage-steps 2000 --no-plots --no-vtu \
  --no-progress --checkpoint-interval 0 --out "$d" --stop-at-step 1 >/dev/null 2>&1
rc=$?
if [ "$rc" -ne 130 ] || ! grep -q '"particles": 100,' "$d/run.json" || ! grep -q '"seed": 10,' "$d/run.json"; then
  echo "FAIL: --particles 0100 --seed 010 (exit $rc) did not run 100 bodies with seed 10:"; cat "$d/run.json"
  failures=$((failures + 1))
fi
echo "numbers_as_typed: $failures failed"
test "$failures" -eq 0
