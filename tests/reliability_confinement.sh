#!/bin/sh
# reliability_confinement.sh HARNESS DIR EXPECT MODE: a triaxial run whose results would mean
# nothing ends with exit 1 and the diagnosis, keeping run.json and history.csv but writing no
# summary.json and leaving no checkpoint (--resume would run into the same stop); the same run with
# --accept-unconfined finishes (exit 0) and says why its numbers are suspect (docs/reliability.md,
# class 7 of the failure table):
#   pressure  --confining-pressure 1 (Pa): 60 bodies end both preparation stages on the cap of 4,000
#             steps with p far from 1 Pa (the 5 % bound); sheared at 0.1 m/s when accepted (the
#             default inertial number at 1 Pa would take millions of steps)
#   servo     --wall-speed 3 (m/s): the walls' servo cannot hold 400 kPa while shearing, the lateral
#             stress strays about 40 % (the bound is 10 %); accepted, summary.json records the error
#             above 0.1 and a warning names it
h="$1"; d="$2"; expect="$3"; mode="$4"
fail() { echo "reliability_confinement ($mode): $*"; exit 1; }
mkdir -p "$(dirname "$d")" || exit 1
rm -rf "$d"
set -- triaxial --boundary walls --particles 60 --strain 0.01 --no-plots --no-vtu --no-progress --checkpoint-interval 0
case "$mode" in
pressure)
  set -- "$@" --confining-pressure 1 --max-stage-steps 4000 --wall-speed 0.1
  refused='did not reach the confining pressure: the isotropic stage ended by its step cap after 4000 steps'
  accepted='warning: the isotropic stage ended on its step cap' ;;
servo)
  set -- "$@" --wall-speed 3
  refused='the lateral stress strayed [0-9.]+ % from the confining 400 kPa while shearing .the servo.s bound is 10 %.'
  accepted='warning: the lateral stress strayed [0-9.]+ % from the confining pressure while shearing' ;;
*) fail "unknown mode" ;;
esac
sh "$expect" 1 "$refused" "$h" "$@" --out "$d" || fail "not refused as meaningless"
test -s "$d/run.json" && test -s "$d/history.csv" || fail "run.json and history.csv not kept"
test ! -e "$d/summary.json" || fail "a summary.json was written"
test ! -e "$d/checkpoint.hmc" || fail "a checkpoint was left for --resume"
sh "$expect" 0 "$accepted" "$h" "$@" --accept-unconfined --overwrite --out "$d" || fail "not finished with --accept-unconfined"
test -s "$d/summary.json" || fail "no summary.json with --accept-unconfined"
if [ "$mode" = servo ]; then
  grep -Eq '"lateral_stress_error_max": (0[.][1-9]|[1-9])' "$d/summary.json" || fail "summary.json's lateral_stress_error_max is not above 0.1"
fi
echo "reliability_confinement ($mode): passed"
