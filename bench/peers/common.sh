# Sourced by the peer scripts (run_peer.sh, run_liggghts.sh): their help text, their two exits
# and their argument checks, written once. The script sets `script` (its name in messages) first.

# --help: the script's header comment, from its second line down to `set -euo pipefail`.
usage() { sed -n '2,/^set -euo/p' "$0" | grep -v '^set -euo' | sed 's/^# \{0,1\}//'; }
die() { echo "$script: $*" >&2; exit 2; }   # bad usage or a missing tool
fail() { echo "$script: $*" >&2; exit 1; }  # a run failed or gave output that could not be read
# need_value OPTION ARGC: an option that takes a value is followed by one.
need_value() { [ "$2" -ge 2 ] || die "$1 needs a value"; }
# need_count NAME VALUE [NOTE]: VALUE is an integer >= 1.
need_count() { [[ "$2" =~ ^[1-9][0-9]*$ ]] || die "$1 = '$2'; valid: an integer >= 1${3:+ ($3)}"; }
