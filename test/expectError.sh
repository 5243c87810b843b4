#!/bin/sh
# expectError.sh REGEX COMMAND...: passes if COMMAND exits non-zero and its output matches REGEX
# (extended regular expression, matched against stdout and stderr together).
regex=$1; shift
out=$("$@" 2>&1); rc=$?
printf '%s\n' "$out"
if [ "$rc" -eq 0 ]; then echo "expectError: '$*' exited 0, expected an error"; exit 1; fi
if [ "$rc" -ge 128 ]; then echo "expectError: '$*' crashed (exit $rc)"; exit 1; fi
printf '%s\n' "$out" | tr '\n' ' ' | grep -Eq -- "$regex" || { echo "expectError: output does not match '$regex'"; exit 1; }
echo "expectError: got the expected error (exit $rc)"
