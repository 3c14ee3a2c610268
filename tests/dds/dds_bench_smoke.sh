#!/usr/bin/env bash
# The DDS transport benchmark's executable streams 30 RGB-D frames between two processes, over
# shared memory and over UDP, and the subscriber reports all 30. Counts only, never timings.
set -u
bench=$EVOLOOP_BIN/evoloop_dds_bench
status=0
for transport in shm udp; do
  out=$(mktemp)
  "$bench" --transport "$transport" sub --expect 30 --timeout 60 >"$out" &
  sub_pid=$!
  "$bench" --transport "$transport" pub --frames 30 --rate 30 --timeout 30
  pub_rc=$?
  wait "$sub_pid"
  sub_rc=$?
  cat "$out"
  if [ "$pub_rc" -ne 0 ] || [ "$sub_rc" -ne 0 ] || ! grep -q 'dds_bench sub: frames=30 ' "$out"; then
    echo "dds_bench_smoke: $transport: FAIL (pub exit $pub_rc, sub exit $sub_rc)"
    status=1
  fi
  rm -f "$out"
done
exit "$status"
