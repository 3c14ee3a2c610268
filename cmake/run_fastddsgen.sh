#!/usr/bin/env bash
# Runs fastddsgen and turns a failure into one error line: fastddsgen itself follows a syntax
# error with a Java stack trace. The full output goes to LOG.
# usage: run_fastddsgen.sh LOG fastddsgen ARGS...
set -u
log=$1
shift
# fastddsgen preprocesses each IDL into java.io.tmpdir/NAME.idl.cc: two builds of the same IDL at
# once on one machine (two build folders) overwrite each other's file there, and one of them gets
# empty generated headers. A private temporary folder per run.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
JAVA_TOOL_OPTIONS="-Djava.io.tmpdir=$tmp${JAVA_TOOL_OPTIONS:+ $JAVA_TOOL_OPTIONS}" "$@" >"$log" 2>&1
rc=$?
if [ "$rc" -ne 0 ]; then
  msg=$(sed 's/\x1b\[[0-9;]*m//g' "$log" | grep -m1 -iE 'error|cannot' || true)
  echo "fastddsgen: ${msg:-failed with exit code $rc (see $log)}" >&2
  exit 1
fi
