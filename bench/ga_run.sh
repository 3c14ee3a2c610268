#!/usr/bin/env bash
# The GA's time budget, measured (docs/benchmarks.md): the paper's full run (population 3,
# 10 generations = 30 episodes of 3 turns at 1 Hz detection) on one simulated robot in
# lockstep, then on two robots (namespaces r1, r2) on the same machine. Prints the median wall
# time of one episode on the robot, the total of each run, and whether both runs found the
# same evaluations (they must: results do not depend on which robot ran them).
# usage: bench/ga_run.sh [--seed N] [--domain ID]   (needs a build: launch_scripts/setup)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin=${EVOLOOP_BUILD_DIR:-$root/build}/bin
seed=3
domain=${ROS_DOMAIN_ID:-42}
while [ $# -gt 0 ]; do
  case $1 in
    --seed) seed=${2:?}; shift 2 ;;
    --domain) domain=${2:?}; shift 2 ;;
    *) echo "ga_run.sh: error: unknown option '$1'" >&2; exit 2 ;;
  esac
done
export ROS_LOCALHOST_ONLY=1 ROS_DOMAIN_ID=$domain
out=$(mktemp -d)
pids=()
cleanup() { kill "${pids[@]}" 2>/dev/null || true; wait 2>/dev/null || true; rm -rf "$out"; }
trap cleanup EXIT

robot() {  # robot ID: base + camera + SLAM in lockstep under namespace ID
  "$bin/evoloop-base" --robot-id "$1" --namespace "$1" --time sim --log-level warn & pids+=($!)
  "$bin/evoloop-sensor" --namespace "$1" --backend sim --time lockstep --rate 1 --preset lab \
    --seed 7 --log-level warn & pids+=($!)
  "$bin/evoloop-slam" --robot-id "$1" --namespace "$1" --lockstep --backend sim --log-level warn &
  pids+=($!)
}

run() {  # run NAME: the paper's GA, prints its wall time
  local start end
  start=$(date +%s.%N)
  "$bin/evoloop-ga" evolve --out "$out/$1" --seed "$seed" --log-level warn >/dev/null
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }'
}

median_episode() {  # the median of wall_duration_s in a run's log
  grep -o '"wall_duration_s":[0-9.e+-]*' "$out/$1/evaluations.jsonl" | cut -d: -f2 | sort -g |
    awk '{ v[NR] = $1 } END { printf "%.2f", NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}

robot r1
one=$(run one)
robot r2
two=$(run two)
echo "one robot:  30 episodes in ${one} s (median episode $(median_episode one) s)"
echo "two robots: 30 episodes in ${two} s (median episode $(median_episode two) s)"
if diff <(cut -d, -f1-5 "$out/one/generations.csv") <(cut -d, -f1-5 "$out/two/generations.csv") \
  >/dev/null; then
  echo "same generations.csv with one and with two robots"
else
  echo "DIFFERENT results with one and two robots" >&2
  exit 1
fi
