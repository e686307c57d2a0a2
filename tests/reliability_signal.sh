#!/bin/sh
# reliability_signal.sh HARNESS DIR SIGNAL DELAY: a tiny triaxial run gets SIGNAL (INT, TERM or HUP)
# after DELAY seconds, or with DELAY "start" as soon as it has said where it writes (its options
# checked, its directory claimed, before the sample is generated: no step taken, whatever the
# machine's speed); it must exit 130 (not die by the signal) with its checkpoint written, and
# the checkpoint must resume to a finished run (docs/reliability.md, class 2).
h="$1"; d="$2"; sig="$3"; delay="$4"
rm -rf "$d" "$d.log"
"$h" triaxial --boundary walls --particles 30 --strain 0.05 --max-stage-steps 2000 --no-plots --no-vtu --no-progress \
  --checkpoint-interval 0 --out "$d" >"$d.log" 2>&1 &
pid=$!
if [ "$delay" = start ]; then
  i=0
  until grep -q "output in" "$d.log" 2>/dev/null; do
    i=$((i + 1)); [ "$i" -gt 3000 ] && { echo "reliability_signal: the run never started"; kill -KILL "$pid"; exit 1; }
    sleep 0.01
  done
else
  sleep "$delay"
fi
kill -"$sig" "$pid"
wait "$pid"; rc=$?
cat "$d.log"
if [ "$rc" -ne 130 ]; then echo "reliability_signal: exit $rc after SIG$sig, expected 130"; exit 1; fi
grep -q "checkpoint written" "$d.log" || { echo "reliability_signal: no 'checkpoint written' message"; exit 1; }
test -s "$d/checkpoint.hmc" || { echo "reliability_signal: no checkpoint"; exit 1; }
"$h" triaxial --resume "$d" --no-progress >"$d.log" 2>&1 || { cat "$d.log"; echo "reliability_signal: the resume failed"; exit 1; }
test -s "$d/summary.json" || { echo "reliability_signal: no summary after the resume"; exit 1; }
