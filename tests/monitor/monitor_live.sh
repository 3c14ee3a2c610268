#!/usr/bin/env bash
# The monitor on a live simulated robot: evoloop-base (simulated time), evoloop-sensor (sim camera
# in lockstep at 1 Hz of simulated time: the next frame as soon as the SLAM answered) and
# evoloop-slam (not lockstep-held: it answers every frame). evoloop-monitor must exit 0 after 10
# SLAM info lines of robot r1 with increasing frame numbers.
set -u
bin=$EVOLOOP_BIN
tmp=$(mktemp -d)
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null; done
  # SIGTERM is a clean DDS shutdown; whatever does not stop within 10 s is killed
  for _ in $(seq 100); do
    alive=0
    for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [ "$alive" = 0 ] && break
    sleep 0.1
  done
  for pid in "${pids[@]}"; do kill -9 "$pid" 2>/dev/null; done
  wait 2>/dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

"$bin/evoloop-base" --time sim --robot-id r1 --log-level warn & pids+=($!)
"$bin/evoloop-sensor" --backend sim --time lockstep --rate 1 --log-level warn & pids+=($!)
"$bin/evoloop-slam" --robot-id r1 --log-level warn & pids+=($!)

"$bin/evoloop-monitor" --count 10 --timeout 60 >"$tmp/out.txt" 2>"$tmp/err.txt"
rc=$?
echo "monitor_live: evoloop-monitor exit $rc; its output:"
sed 's/^/  | /' "$tmp/out.txt" "$tmp/err.txt"

failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}
[ "$rc" -eq 0 ] || fail "evoloop-monitor exited $rc"
grep '^slam ' "$tmp/out.txt" >"$tmp/slam.txt"
n=$(grep -c . "$tmp/slam.txt")
[ "$n" -eq 10 ] || fail "$n SLAM info lines, want 10"
[ "$(grep -c 'robot=r1 ' "$tmp/slam.txt")" -eq "$n" ] || fail "SLAM info lines without robot r1"
previous=-1
while read -r line; do
  frame=$(sed -n 's/.* frame=\([0-9]\{1,\}\) .*/\1/p' <<<"$line")
  if [ -z "$frame" ]; then
    fail "no frame number in '$line'"
  elif [ "$frame" -le "$previous" ]; then
    fail "frame $frame after frame $previous"
  else
    previous=$frame
  fi
done <"$tmp/slam.txt"
for pid in "${pids[@]}"; do
  kill -0 "$pid" 2>/dev/null || fail "a robot process (pid $pid) ended early"
done
echo "monitor_live: $failures failure(s)"
[ "$failures" -eq 0 ]
