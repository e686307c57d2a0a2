#!/bin/sh
# reliability_signal.sh HARNESS DIR SIGNAL EVENT: a small triaxial run gets SIGNAL (INT, TERM or HUP)
# as soon as its log shows EVENT, and must exit 130 (not die by the signal) with its checkpoint
# written; the checkpoint must then resume to a finished run (docs/reliability.md, class 2).
#   EVENT "start": the line that says where the run writes (its options checked, its directory
#     claimed, before the sample is generated: no step taken);
#   otherwise an extended regular expression for one of the run's progress lines (on a log, one
#     line per 10 % of a stage: "compaction  [##....]  10.0%  ..."), e.g. 'compaction .* 10\.0%'.
# Nothing here waits for a fixed time. The signal follows the event by the few milliseconds of one
# poll, and the run is long enough by its own options that it is still going then on any host: the
# shearing to 10 % strain takes about 2 s on a fast idle host, 200 polls.
h="$1"; d="$2"; sig="$3"; event="$4"
log="$d.log"
mkdir -p "$(dirname "$d")" || exit 1
rm -rf "$d" "$log"
"$h" triaxial --boundary walls --particles 30 --strain 0.1 --max-stage-steps 2000 --accept-unconfined --no-plots --no-vtu \
  --checkpoint-interval 0 --out "$d" >"$log" 2>&1 &
pid=$!
if [ "$event" = start ]; then pattern="output in"; else pattern="$event"; fi
. "$(dirname "$0")/wait_for_log.sh"
wait_for_log "$log" "$pid" "$pattern" || exit 1
kill -"$sig" "$pid"
wait "$pid"; rc=$?
cat "$log"
if [ "$rc" -eq 0 ]; then echo "reliability_signal: the run finished before SIG$sig reached it (exit 0, expected 130)"; exit 1; fi
if [ "$rc" -ne 130 ]; then echo "reliability_signal: exit $rc after SIG$sig, expected 130"; exit 1; fi
grep -q "checkpoint written" "$log" || { echo "reliability_signal: no 'checkpoint written' message"; exit 1; }
test -s "$d/checkpoint.hmc" || { echo "reliability_signal: no checkpoint"; exit 1; }
test ! -e "$d/summary.json" || { echo "reliability_signal: a summary beside the checkpoint: the run had finished"; exit 1; }
"$h" triaxial --resume "$d" --no-progress >"$log" 2>&1 || { cat "$log"; echo "reliability_signal: the resume failed"; exit 1; }
test -s "$d/summary.json" || { echo "reliability_signal: no summary after the resume"; exit 1; }
test ! -e "$d/checkpoint.hmc" || { echo "reliability_signal: the checkpoint is left after the finished resume"; exit 1; }
