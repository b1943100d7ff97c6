#!/usr/bin/env bash
# expect_failure.sh <text> <command> [args...]: passes when the command exits non-zero, prints
# exactly one line of error output containing <text>, and leaves no core dump.
set -u
expected="$1"
shift
output="$("$@" 2>&1 >/dev/null)"
status=$?
if (( status == 0 )); then
  echo "expected a failure, got exit 0: $*"
  exit 1
fi
if (( status > 128 )); then
  echo "killed by signal $((status - 128)): $*"
  exit 1
fi
lines=$(printf '%s\n' "$output" | grep -c .)
if (( lines != 1 )); then
  printf 'expected one line of error output, got %d:\n%s\n' "$lines" "$output"
  exit 1
fi
if [[ "$output" != *"$expected"* ]]; then
  printf 'error output lacks "%s":\n%s\n' "$expected" "$output"
  exit 1
fi
echo "ok: $output"
