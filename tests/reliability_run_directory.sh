#!/bin/sh
# reliability_run_directory.sh HARNESS DIR MODE [PLUGIN]: a triaxial run into DIR meets, while it is
# running, what MODE names (docs/reliability.md, run directories and damaged plugins):
#   out          a second run into DIR, with --overwrite: refused (exit 2, "a run is running in it
#                (process PID)"); the first finishes undisturbed
#   resume       a second `--resume DIR` of a resumed run: refused the same way (two processes must not
#                step one run); the first finishes
#   final_write  the last write fails (summary.json is made a directory, as a full disk makes it fail):
#                exit 1 naming --resume, the finished run kept in its checkpoint; a new run into DIR is
#                told the run was interrupted (not "finished"); --resume writes the outputs
#   plugin_swap  the plugin file the run loaded (a copy of PLUGIN) is truncated and rewritten in place:
#                the run finishes (it runs from its private copy) and records the loaded bytes' hash
# Each second action waits for an event the run reports (the "output in" line, a progress line),
# never a fixed time; the run (to 10 % strain, about 2 s on a fast idle host) is still going then.
h="$1"; d="$2"; mode="$3"; plugin="$4"
here=$(dirname "$0")
. "$here/wait_for_log.sh"
fail() { echo "reliability_run_directory ($mode): $*"; exit 1; }
mkdir -p "$(dirname "$d")" || exit 1
rm -rf "$d" "$d.log" "$d.stopped.log" "$d.second.log" "$d.plugin.so"
log="$d.log"; second="$d.second.log"
set -- triaxial --boundary walls --particles 30 --strain 0.1 --max-stage-steps 2000 --accept-unconfined --no-plots --no-vtu --checkpoint-interval 0

case "$mode" in
out)
  "$h" "$@" --out "$d" >"$log" 2>&1 &
  pid=$!
  wait_for_log "$log" "$pid" "output in" || exit 1
  "$h" "$@" --out "$d" --overwrite >"$second" 2>&1; rc=$?
  cat "$second"
  [ "$rc" -eq 2 ] || fail "a second run with --overwrite into the running run's directory exited $rc, expected 2"
  grep -q "a run is running in it (process $pid)" "$second" || fail "the refusal does not say the run is running (process $pid)"
  wait "$pid" || { cat "$log"; fail "the first run failed (exit $?)"; }
  ;;
resume)
  "$h" "$@" --out "$d" --stop-at-step 300 >"$d.stopped.log" 2>&1
  [ $? -eq 130 ] || { cat "$d.stopped.log"; fail "the run did not stop at step 300 with its checkpoint"; }
  # The resumed run logs into a file of its own: the stopped run's log shows the same progress
  # lines, and a wait on it could end before the background shell had truncated it, so that the
  # second --resume started first, took the run and finished it (exit 0).
  "$h" triaxial --resume "$d" >"$log" 2>&1 &
  pid=$!
  wait_for_log "$log" "$pid" "^compaction .*%" || exit 1
  "$h" triaxial --resume "$d" --no-progress >"$second" 2>&1; rc=$?
  cat "$second"
  [ "$rc" -eq 2 ] || fail "a second --resume of the running run exited $rc, expected 2"
  grep -q -- "--resume $d: a run is running in it (process $pid)" "$second" || fail "the refusal does not say the run is running (process $pid)"
  wait "$pid" || { cat "$log"; fail "the resumed run failed (exit $?)"; }
  ;;
final_write)
  "$h" "$@" --out "$d" >"$log" 2>&1 &
  pid=$!
  wait_for_log "$log" "$pid" "output in" || exit 1
  mkdir "$d/summary.json" || fail "cannot make the obstacle"
  wait "$pid"; rc=$?
  cat "$log"
  [ "$rc" -eq 1 ] || fail "exit $rc after the last write failed, expected 1"
  grep -q "the run finished and its summary and history are kept in $d/checkpoint.hmc" "$log" || fail "the message does not say where the run is kept"
  grep -q -- "--resume $d' writes them" "$log" || fail "the message does not name --resume"
  test -s "$d/checkpoint.hmc" || fail "no checkpoint: the finished run is lost"
  rmdir "$d/summary.json"
  sh "$here/expect_exit.sh" 2 "no process is running it; it was interrupted [(]checkpoint.hmc[)]: continue it with --resume" \
    "$h" "$@" --out "$d" || fail "a new run into the directory was not told to resume the run"
  "$h" triaxial --resume "$d" --no-progress >"$log" 2>&1 || { cat "$log"; fail "the resume failed"; }
  ;;
plugin_swap)
  cp "$plugin" "$d.plugin.so" || exit 1
  "$h" --model "$d.plugin.so" "$@" --out "$d" >"$log" 2>&1 &
  pid=$!
  wait_for_log "$log" "$pid" "^compaction .* 10[.]0%" || exit 1
  : >"$d.plugin.so"                                  # truncated in place while the run uses it,
  printf 'rewritten in place\n' >>"$d.plugin.so"     # then rewritten (what `cp new.so` does)
  wait "$pid"; rc=$?
  cat "$log"
  [ "$rc" -eq 0 ] || fail "exit $rc after the plugin file was truncated and rewritten, expected 0"
  hash=$("$h" --model "$plugin" plugin-info --json | sed -n 's/.*"hash": "\([0-9a-f]*\)".*/\1/p')
  [ -n "$hash" ] || fail "no hash from plugin-info"
  grep -q "\"hash\": \"$hash\"" "$d/summary.json" || fail "summary.json does not record the loaded plugin's hash $hash"
  ;;
*)
  fail "unknown mode"
  ;;
esac
test -s "$d/summary.json" || fail "no summary.json"
test ! -e "$d/checkpoint.hmc" || fail "a checkpoint is left beside the finished run's summary"
grep -q '"final_axial_strain": 0.1,' "$d/summary.json" || fail "summary.json is not the 10 % run's"
