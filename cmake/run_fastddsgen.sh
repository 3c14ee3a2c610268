#!/usr/bin/env bash
# Runs fastddsgen and turns a failure into one error line: fastddsgen itself follows a syntax
# error with a Java stack trace. The full output goes to LOG.
# usage: run_fastddsgen.sh LOG fastddsgen ARGS...
set -u
log=$1
shift
"$@" >"$log" 2>&1
rc=$?
if [ "$rc" -ne 0 ]; then
  msg=$(sed 's/\x1b\[[0-9;]*m//g' "$log" | grep -m1 -iE 'error|cannot' || true)
  echo "fastddsgen: ${msg:-failed with exit code $rc (see $log)}" >&2
  exit 1
fi
