#!/bin/sh
# reliability_signal_twoparticle.sh HARNESS DIR: a command without a checkpoint (twoparticle) stops
# on SIGTERM with a message and exit 143, not by the signal (docs/reliability.md, class 2). The run
# (--dt 1e-13: 7e7 steps, tens of seconds) is signalled as soon as its first progress line is in
# its log: its handlers are installed then, and most of its steps are still to come on any host.
h="$1"; d="$2"
mkdir -p "$d" || exit 1
log="$d/log"
"$h" twoparticle --dt 1e-13 >"$log" 2>&1 &
pid=$!
. "$(dirname "$0")/wait_for_log.sh"
wait_for_log "$log" "$pid" "^approach " || exit 1
kill -TERM "$pid"
wait "$pid"; rc=$?
cat "$log"
test "$rc" -eq 143 || { echo "reliability_signal_twoparticle: exit $rc after SIGTERM, expected 143"; exit 1; }
grep -q 'interrupted by SIGTERM' "$log" || { echo "reliability_signal_twoparticle: no 'interrupted by SIGTERM' message"; exit 1; }
