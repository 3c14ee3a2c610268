#!/usr/bin/env bash
# The bag tool's speed (docs/bags.md): records the simulated RGB-D camera (640x480 rgb8 + 16UC1,
# camera info) in real time at 30 Hz for 60 s and counts what reached the bag against what the
# camera sent; then plays that bag in lockstep into evoloop-slam (one frame per SLAM answer)
# and, for comparison, as fast as the player reads it with nobody answering. Run it inside
# tests/isolated.sh (its own network namespace and /dev/shm) or on an idle host.
# usage: bench/bag_bench.sh [--seconds S] [--rate HZ]   (needs a build: launch_scripts/setup)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin=${EVOLOOP_BUILD_DIR:-$root/build}/bin
seconds=60
rate=30
while [ $# -gt 0 ]; do
  case $1 in
    --seconds) seconds=${2:?}; shift 2 ;;
    --rate) rate=${2:?}; shift 2 ;;
    *) echo "bag_bench.sh: error: unknown option '$1'" >&2; exit 2 ;;
  esac
done
frames=$((seconds * rate))
out=$(mktemp -d)
pids=()
cleanup() { kill "${pids[@]}" 2>/dev/null || true; wait 2>/dev/null || true; rm -rf "$out"; }
trap cleanup EXIT
now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }
count() {  # count BAG TOPIC: messages of a topic in a bag
  "$bin/evoloop-bag" info "$1" | grep "Topic: $2 " | sed 's/.*Count: \([0-9]*\).*/\1/'
}

echo "recording $frames frames ($seconds s at $rate Hz) ..."
"$bin/evoloop-bag" record -o "$out/bag" --log-level warn rt/camera/rgb/image_raw \
  rt/camera/depth/image_raw rt/camera/rgb/camera_info & recorder=$!
"$bin/evoloop-base" --time wall --log-level warn & pids+=($!)
sleep 2  # the recorder subscribes as the topics appear
start=$(now)
"$bin/evoloop-sensor" --backend sim --time real --rate "$rate" --frames "$frames" --preset lab \
  --log-level warn
end=$(now)
sleep 2
kill -INT "$recorder"
wait "$recorder"
kill "${pids[@]}"; wait 2>/dev/null || true; pids=()
size=$(du -sm "$out/bag" | cut -f1)
echo "| camera sent | rgb | depth | camera info | in | bag |"
echo "|---:|---:|---:|---:|---:|---:|"
echo "| $frames | $(count "$out/bag" /camera/rgb/image_raw) | $(count "$out/bag" /camera/depth/image_raw) |" \
  "$(count "$out/bag" /camera/rgb/camera_info) | $(elapsed "$start" "$end") s | $size MB |"

echo "lockstep replay into evoloop-slam ..."
"$bin/evoloop-slam" --log-level warn & pids+=($!)
start=$(now)
"$bin/evoloop-bag" play "$out/bag" --lockstep rt/slam/info --log-level warn
end=$(now)
kill "${pids[@]}"; wait 2>/dev/null || true; pids=()
t=$(elapsed "$start" "$end")
echo "| lockstep into evoloop-slam | $frames frames in $t s | $(awk -v n="$frames" -v t="$t" 'BEGIN { printf "%.0f", n / t }') frames/s |"
start=$(now)
"$bin/evoloop-bag" play "$out/bag" --rate 1000000 --log-level warn
end=$(now)
t=$(elapsed "$start" "$end")
echo "| the player alone (--rate 1000000, no reader) | $frames frames in $t s | $(awk -v n="$frames" -v t="$t" 'BEGIN { printf "%.0f", n / t }') frames/s |"
