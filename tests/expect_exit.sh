#!/bin/sh
# expect_exit.sh CODE PATTERN COMMAND...: run COMMAND; pass only if it exits with CODE and its
# output (stdout and stderr) matches the extended regular expression PATTERN.
code="$1"; pattern="$2"; shift 2
output=$("$@" 2>&1); status=$?
printf '%s\n' "$output"
if [ "$status" -ne "$code" ]; then echo "expect_exit: exit status $status, expected $code"; exit 1; fi
printf '%s\n' "$output" | grep -Eq -- "$pattern" || { echo "expect_exit: output does not match '$pattern'"; exit 1; }
