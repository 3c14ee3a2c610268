#!/usr/bin/env bash
# How well each GA method does on rooms it never saw (docs/ga.md "Measured"): for every mode and
# GA seed, a GA run in a training room of the preset (the robot's budget: the mode's 30
# episodes), then the testing phase of its best parameters against RTAB-Map's defaults in
# held-out rooms (layouts and poster images never used in training), --runs episodes each.
# Training rooms are the preset's rooms 1..; the held-out rooms are 1001.. for every mode and
# seed alike, so every method is tested on the same rooms. Prints one line per run and a summary
# per mode; every run's files stay in --out.
#
# usage: bench/ga_method.sh [--preset hard] [--modes "paper evoloop evoloop-portable"]
#          [--seeds "1 2 3 4 5"] [--rooms 5] [--runs 3] [--robots 2] [--judge auto]
#          [--test-rooms-from 1001] [--out DIR] [--domain ID]   (needs a build: launch_scripts/setup)
#   --robots N   simulated robots in the training room; the episodes and their results are the
#                same with any number (lockstep), only the wall time differs
#   --judge J    the training fitness's judge: auto, ground_truth or odometry (the validation
#                always reports both judges' counts)
#   --test-rooms-from N  the first testing room (1001, the held-out rooms); a method is chosen on
#                another set (101.., the development rooms) before it is run on the held-out ones
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin=${EVOLOOP_BUILD_DIR:-$root/build}/bin
preset=hard
modes="paper evoloop evoloop-portable"
seeds="1 2 3 4 5"
rooms=5
runs=3
robots=2
judge=auto
test_rooms_from=1001
out=""
domain=${ROS_DOMAIN_ID:-60}
while [ $# -gt 0 ]; do
  case $1 in
    --preset|--modes|--seeds|--rooms|--runs|--robots|--judge|--out|--domain)
      [ $# -ge 2 ] || { echo "ga_method.sh: error: $1 needs a value" >&2; exit 2; }
      declare "${1#--}=$2"; shift 2 ;;
    --test-rooms-from)
      [ $# -ge 2 ] || { echo "ga_method.sh: error: $1 needs a value" >&2; exit 2; }
      [[ $2 =~ ^[1-9][0-9]*$ ]] || { echo "ga_method.sh: error: $1 needs a room number" >&2; exit 2; }
      test_rooms_from=$2; shift 2 ;;
    -h|--help) sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "ga_method.sh: error: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
out=${out:-$(mktemp -d)}
mkdir -p "$out"
export ROS_LOCALHOST_ONLY=1
train_domain=$domain
test_domain=$((domain + 1))
pids=()
training=()
cleanup() { kill "${pids[@]}" 2>/dev/null || true; wait 2>/dev/null || true; }
trap cleanup EXIT

robot() {  # robot DOMAIN ID ROOM_SEED LOG: base + camera + SLAM in lockstep under namespace ID
  local d=$1 id=$2 room=$3 log=$4
  ROS_DOMAIN_ID=$d "$bin/evoloop-base" --robot-id "$id" --namespace "$id" --time sim \
    --log-level warn >>"$log" 2>&1 & pids+=($!)
  ROS_DOMAIN_ID=$d "$bin/evoloop-sensor" --namespace "$id" --backend sim --time lockstep \
    --rate 1 --preset "$preset" --seed "$room" --log-level warn >>"$log" 2>&1 & pids+=($!)
  ROS_DOMAIN_ID=$d "$bin/evoloop-slam" --robot-id "$id" --namespace "$id" --lockstep \
    --backend sim --log-level warn >>"$log" 2>&1 & pids+=($!)
}

# The testing rooms, one robot each, for the whole bench.
for k in $(seq 0 $((rooms - 1))); do
  robot "$test_domain" "room$((test_rooms_from + k))" "$((test_rooms_from + k))" "$out/robots_test.log"
done

summary=()
for mode in $modes; do
  for seed in $seeds; do
    dir=$out/$mode/s$seed
    rm -rf "$dir"
    mkdir -p "$dir"
    # The training room of this seed: the preset's room number `seed`, robots r1..rN.
    for p in "${training[@]}"; do kill "$p" 2>/dev/null || true; done
    for p in "${training[@]}"; do wait "$p" 2>/dev/null || true; done
    training=()
    before=${#pids[@]}
    for r in $(seq 1 "$robots"); do robot "$train_domain" "r$r" "$seed" "$dir/robots_train.log"; done
    training=("${pids[@]:$before}")
    start=$(date +%s)
    ROS_DOMAIN_ID=$train_domain "$bin/evoloop-ga" evolve --mode "$mode" --seed "$seed" \
      --judge "$judge" --out "$dir/train" --log-level warn >"$dir/train.log" 2>&1
    trained=$(date +%s)
    ROS_DOMAIN_ID=$test_domain "$bin/evoloop-ga" validate --params "$dir/train/best.json" \
      --rooms "$rooms" --runs "$runs" --seed "$seed" --out "$dir/validate" --log-level warn \
      >"$dir/validate.log" 2>&1
    done_at=$(date +%s)
    line=$(python3 - "$dir/validate/validation.json" "$mode" "$seed" \
      "$((trained - start))" "$((done_at - trained))" <<'PY'
import json, sys
v = json.load(open(sys.argv[1]))
mode, seed, train_s, test_s = sys.argv[2:6]
runs = len(v["evolved"]["runs"])
print(f"{mode:17s} seed {seed}: evolved {v['evolved_true_positives']:4d} TP {v['evolved_false_positives']:3d} FP"
      f" | default {v['default_true_positives']:4d} TP {v['default_false_positives']:3d} FP"
      f" | ratio {v['true_positive_ratio']:.2f}x | runs without FP {v['evolved_runs_without_false']}/{runs}"
      f" | recall {100 * v['evolved_recall']:.1f} % vs {100 * v['default_recall']:.1f} %"
      f" | permutation p {v['paired_permutation_p']:.3g} | train {train_s} s, test {test_s} s")
PY
)
    echo "$line"
    summary+=("$line")
  done
done
python3 - "$out" $modes <<'PY'
import json, os, statistics, sys
out, modes = sys.argv[1], sys.argv[2:]
print("\nper mode over its seeds (ratio = evolved true loop closures / default's, held-out rooms):")
for mode in modes:
    rows = []
    for name in sorted(os.listdir(os.path.join(out, mode))):
        path = os.path.join(out, mode, name, "validate", "validation.json")
        if os.path.exists(path):
            rows.append(json.load(open(path)))
    if not rows:
        continue
    ratios = [r["true_positive_ratio"] for r in rows]
    fp = [r["evolved_false_positives"] for r in rows]
    clean = [r["evolved_runs_without_false"] for r in rows]
    n = len(rows[0]["evolved"]["runs"])
    # Where the odometry judge agrees with the true poses: every closure of the validation runs
    # and of the training episodes, judged by both.
    both = sum(r["judged_by_both"] for r in rows)
    agree = sum(r["judges_agree"] for r in rows)
    for name in sorted(os.listdir(os.path.join(out, mode))):
        log = os.path.join(out, mode, name, "train", "evaluations.jsonl")
        if not os.path.exists(log):
            continue
        for line in open(log):
            for c in json.loads(line).get("closures", []):
                if c[3] is not None and c[4] is not None:
                    both += 1
                    agree += c[3] == c[4]
    judges = f" | judges agree on {agree}/{both} closures" + (f" ({100 * agree / both:.2f} %)" if both else "")
    print(f"{mode:17s} {len(rows)} seeds: ratio mean {statistics.mean(ratios):.2f}x"
          f" (min {min(ratios):.2f}, max {max(ratios):.2f}"
          + (f", sd {statistics.stdev(ratios):.2f})" if len(rows) > 1 else ")")
          + f" | false positives {sum(fp)} in all | runs without FP: min {min(clean)}/{n}" + judges)
PY
echo "outputs in $out"
