# Sourced by the signal tests: wait_for_log LOG PID PATTERN returns 0 once LOG has a line that
# matches the extended regular expression PATTERN, and 1 (after printing LOG and why) if the
# process PID ends first. There is no time limit: the event or the end of the run ends the wait
# (ctest's TIMEOUT bounds a run that neither prints nor ends).
wait_for_log() {
  until grep -Eq "$3" "$1" 2>/dev/null; do
    if ! kill -0 "$2" 2>/dev/null; then
      wait "$2"; wait_rc=$?
      cat "$1"
      echo "$(basename "$0"): the run ended (exit $wait_rc) before its log showed '$3'"
      return 1
    fi
    sleep 0.01
  done
}
