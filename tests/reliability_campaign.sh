#!/bin/sh
# reliability_campaign.sh HARNESS DIR MODE: a campaign into DIR (Shape1, walls, 30 particles, to 10 %
# strain) meets what MODE names (docs/reliability.md, run directories):
#   two        a second campaign into DIR (to 5 %) while the first runs: refused (exit 2, "a campaign
#              is running in it (process PID)"); the first's outputs are all the 10 % campaign's
#   sigkill    the campaign (two runs at once, to 50 %) is killed with SIGKILL: each of its runs stops with a
#              checkpoint (no run is left running, none finishes on its own), and the same command
#              again finishes both
#   replicate  a triaxial run started by hand into DIR/Shape1/rep1: the campaign refuses, naming the
#              replicate and the process, and launches nothing
# The campaign is acted on when its runs' logs show the "output in" line, never after a fixed time.
h="$1"; d="$2"; mode="$3"
here=$(dirname "$0")
. "$here/wait_for_log.sh"
fail() { echo "reliability_campaign ($mode): $*"; exit 1; }
mkdir -p "$(dirname "$d")" || exit 1
rm -rf "$d" "$d.log" "$d.second.log" "$d.run.log"
log="$d.log"; second="$d.second.log"
set -- campaign --samples Shape1 --boundary walls --particles 30 --max-stage-steps 2000 --accept-unconfined --no-plots --out "$d"

# gone PID: the process has ended (no longer in /proc, or a zombie not yet reaped by its new parent).
gone() { [ ! -e "/proc/$1" ] || grep -q '^State:[[:space:]]*Z' "/proc/$1/status" 2>/dev/null; }

case "$mode" in
two)
  "$h" "$@" --replicates 1 --jobs 1 --strain 0.1 >"$log" 2>&1 &
  cpid=$!
  wait_for_log "$d/Shape1/rep1/log.txt" "$cpid" "output in" || exit 1
  "$h" "$@" --replicates 1 --jobs 1 --strain 0.05 >"$second" 2>&1; rc=$?
  cat "$second"
  [ "$rc" -eq 2 ] || fail "a second campaign into the running one's directory exited $rc, expected 2"
  grep -q "campaign --out $d: a campaign is running in it (process $cpid)" "$second" || fail "the refusal does not say a campaign is running (process $cpid)"
  wait "$cpid" || { cat "$log"; fail "the first campaign failed (exit $?)"; }
  grep -q "^campaign: 1 run, about [0-9.e]* body-steps in all" "$log" || fail "the campaign did not print its total estimate"
  grep -q "to 10 % axial strain" "$d/campaign.md" || fail "campaign.md is not the 10 % campaign's"
  grep -q '"final_axial_strain": 0.1,' "$d/campaign.json" || fail "campaign.json is not the 10 % campaign's"
  grep -q '"final_axial_strain": 0.1,' "$d/Shape1/rep1/summary.json" || fail "the run's summary.json is not a 10 % run's"
  grep -q '"final_axial_strain": 0.1,' "$d/Shape1/rep1/run.json" || fail "the run's run.json is not a 10 % run's"
  ;;
sigkill)
  # To 50 % strain: each run takes seconds, not the 0.6 s of a 10 % run, which a loaded host could
  # let finish between its first log line and the kill.
  "$h" "$@" --replicates 2 --jobs 2 --strain 0.5 >"$log" 2>&1 &
  cpid=$!
  for r in 1 2; do wait_for_log "$d/Shape1/rep$r/log.txt" "$cpid" "output in" || exit 1; done
  runs=""
  for status in /proc/[0-9]*/status; do
    [ "$(sed -n 's/^PPid:[[:space:]]*//p' "$status" 2>/dev/null)" = "$cpid" ] || continue
    p=${status#/proc/}; runs="$runs ${p%/status}"
  done
  [ "$(echo $runs | wc -w)" -eq 2 ] || fail "expected the campaign's two runs, found:$runs"
  kill -KILL "$cpid"
  wait "$cpid"
  # Each run ends on its own (the SIGTERM the kernel sends when the campaign dies); a run left
  # running would hold this loop until ctest's TIMEOUT.
  for p in $runs; do until gone "$p"; do sleep 0.01; done; done
  for r in 1 2; do
    cat "$d/Shape1/rep$r/log.txt"
    test -s "$d/Shape1/rep$r/checkpoint.hmc" || fail "replicate $r has no checkpoint: its run did not stop with the campaign"
    test ! -e "$d/Shape1/rep$r/summary.json" || fail "replicate $r finished: its run went on after the campaign was killed"
  done
  "$h" "$@" --replicates 2 --jobs 2 --strain 0.5 >"$log" 2>&1 || { cat "$log"; fail "the same campaign again failed"; }
  grep -q "2 of 2 runs completed" "$d/campaign.md" || fail "campaign.md does not show both runs completed"
  for r in 1 2; do test ! -e "$d/Shape1/rep$r/checkpoint.hmc" || fail "replicate $r kept its checkpoint"; done
  ;;
replicate)
  mkdir -p "$d/Shape1" || exit 1
  "$h" triaxial --sample Shape1 --boundary walls --particles 30 --strain 0.1 --max-stage-steps 2000 --accept-unconfined --no-plots --no-vtu \
    --checkpoint-interval 0 --out "$d/Shape1/rep1" >"$d.run.log" 2>&1 &
  pid=$!
  wait_for_log "$d.run.log" "$pid" "output in" || exit 1
  sh "$here/expect_exit.sh" 2 "campaign: Shape1 replicate 1 [(]$d/Shape1/rep1[)] is running [(]process $pid[)]" \
    "$h" "$@" --replicates 1 --jobs 1 --strain 0.1 || fail "the campaign did not refuse the running replicate"
  test ! -e "$d/Shape1/rep1/log.txt" || fail "the campaign launched a run beside the running one"
  kill -TERM "$pid"
  wait "$pid"; rc=$?
  [ "$rc" -eq 130 ] || { cat "$d.run.log"; fail "the run by hand exited $rc after SIGTERM, expected 130"; }
  ;;
*)
  fail "unknown mode"
  ;;
esac
