#!/usr/bin/env bash
# The feature genes' ranges on real images (docs/ga.md "Feature genes on real images"): every
# GFTT/QualityLevel x GFTT/MinDistance point of the old ranges on the corridor's calibration part
# (corridor-a: the images 41-62 that close a loop), in two contexts: (i) every other parameter
# at RTAB-Map's default, (ii) the other appearance genes at their loosest end (Kp/MaxFeatures
# 1000, Mem/STMSize 5). Prints correct/wrong loop closures per point, one table per context.
# The corridor's report part (corridor-b) is not run here: it is for reporting only.
#
# usage: bench/gftt_calibration.sh [--sequence corridor-a] [--out DIR]
#          (needs a build: launch_scripts/setup, and the shared data: evoloop_real_sequences)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin=${EVOLOOP_BUILD_DIR:-$root/build}/bin
sequence=corridor-a
out=""
while [ $# -gt 0 ]; do
  case $1 in
    --sequence|--out)
      [ $# -ge 2 ] || { echo "gftt_calibration.sh: error: $1 needs a value" >&2; exit 2; }
      declare "${1#--}=$2"; shift 2 ;;
    -h|--help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "gftt_calibration.sh: error: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
out=${out:-$(mktemp -d)}
mkdir -p "$out"
qualities="0.0001 0.0002 0.0003 0.0004 0.0005 0.0006 0.0007 0.0008 0.0009 0.001"
distances="1 2 3 4 5 6 7"
for q in $qualities; do
  for d in $distances; do
    printf '[Core]\nGFTT/QualityLevel=%s\nGFTT/MinDistance=%s\n' "$q" "$d" >"$out/i_${q}_${d}.ini"
    printf '[Core]\nGFTT/QualityLevel=%s\nGFTT/MinDistance=%s\nKp/MaxFeatures=1000\nMem/STMSize=5\n' \
      "$q" "$d" >"$out/ii_${q}_${d}.ini"
  done
done
files=()
for c in i ii; do for q in $qualities; do for d in $distances; do
  files+=("$out/${c}_${q}_${d}.ini")
done; done; done
"$bin/evoloop_real_sequences" --sequences "$sequence" "${files[@]}" 2>/dev/null >"$out/counts.txt"
# counts.txt: sequence, label (file name; "RTAB-Map defaults" first), frames, accepted, correct,
# wrong, revisits.
awk -v qualities="$qualities" -v distances="$distances" -v seq="$sequence" '
  $1 == seq && $2 == "RTAB-Map" { print seq ", RTAB-Map defaults: " $(NF-2) " correct, " $(NF-1) " wrong"; next }
  $1 == seq { cell[$2] = $(NF-2) "/" $(NF-1) }
  END {
    nq = split(qualities, q, " "); nd = split(distances, d, " ")
    split("i ii", ctx, " ")
    title["i"] = "(i) other parameters at the defaults"
    title["ii"] = "(ii) Kp/MaxFeatures 1000, Mem/STMSize 5"
    for (c = 1; c <= 2; ++c) {
      printf "\n%s: correct/wrong, rows GFTT/QualityLevel, columns GFTT/MinDistance\n", title[ctx[c]]
      printf "%-8s", ""; for (j = 1; j <= nd; ++j) printf " %6s", d[j]; printf "\n"
      for (i = 1; i <= nq; ++i) {
        printf "%-8s", q[i]
        for (j = 1; j <= nd; ++j) printf " %6s", cell[ctx[c] "_" q[i] "_" d[j] ".ini"]
        printf "\n"
      }
    }
  }' "$out/counts.txt"
