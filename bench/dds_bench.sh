#!/usr/bin/env bash
# DDS transport benchmark (docs/benchmarks.md, "DDS transport"), all parts in one run:
#   1. the RGB-D stream (640x480 rgb8 + 16UC1, 30 Hz) between two processes on this host, over
#      Fast DDS shared memory and over UDP only: frames sent/received/lost, latency, CPU;
#   2. the highest sustained rate of 1.5 MB samples, Fast DDS against Cyclone DDS's ddsperf,
#      both reliable keep-all over UDP loopback (and Fast DDS over shared memory, and with the
#      camera QoS, for reference);
#   3. the RGB-D stream across two network namespaces joined by a veth pair (UDP): a clean link,
#      packet loss (nftables; this kernel has no netem), the same loss with the kernel's IP
#      reassembly limits raised, 100 ms +- 20 ms latency each way (evoloop-netdelay, an NFQUEUE
#      delay line), that latency with the tuned loss, and a rate limit (tbf). Needs root.
# Every one-host run happens in a private network namespace with loopback only (and a private
# /dev/shm), through tests/isolated.sh, so nothing leaves the machine and no other DDS
# participant on the host disturbs it. Prints one markdown table.
# usage: bench/dds_bench.sh [--bin DIR] [--duration S] [--max-duration S] [--repeat N]
#                           [--loss PCT] [--rate-limit RATE] [--parts 123]
#   --bin: where evoloop_dds_bench is ($EVOLOOP_BIN, else build/bin); --duration: s of each
#   stream run (60); --max-duration: s of each maximum-rate run (15); --repeat: runs of every
#   measurement (2); --loss: % of packets dropped each way in part 3 (1); --rate-limit: tbf
#   rate in part 3 (500mbit, empty to skip); --parts: which of the three parts to run (123).
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(dirname "$here")
bin=${EVOLOOP_BIN:-$repo/build/bin}
duration=60 max_duration=15 repeat=2 loss=1 rate_limit=500mbit parts=123
while [ $# -gt 0 ]; do
  case $1 in
    --bin) bin=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --max-duration) max_duration=$2; shift 2 ;;
    --repeat) repeat=$2; shift 2 ;;
    --loss) loss=$2; shift 2 ;;
    --rate-limit) rate_limit=$2; shift 2 ;;
    --parts) parts=$2; shift 2 ;;
    -h|--help) sed -n '2,/^set -uo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "dds_bench: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
bench=$bin/evoloop_dds_bench
if [ ! -x "$bench" ]; then
  echo "dds_bench: $bench not found; build it: ninja -C build evoloop_dds_bench" >&2
  exit 2
fi
have_ddsperf=1
command -v ddsperf >/dev/null || have_ddsperf=0
# A domain of its own, in case isolated.sh has to fall back to the host's loopback.
export ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-$((150 + $$ % 80))}
tmp=$(mktemp -d)
rows=$tmp/rows
: >"$rows"
sensor_ns=evoloop-bench-sensor-$$ slam_ns=evoloop-bench-slam-$$
remove_hosts() {
  for ns in "$sensor_ns" "$slam_ns"; do
    if ip netns list 2>/dev/null | grep -qw "$ns"; then
      for p in $(ip netns pids "$ns" 2>/dev/null); do kill -9 "$p" 2>/dev/null || true; done
      ip netns del "$ns" 2>/dev/null || true
    fi
  done
}
cleanup() {
  remove_hosts
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

kv() { grep -o "$1=[^ ]*" <<<"$2" | head -1 | cut -d= -f2; }  # kv KEY LINE
log() { echo "dds_bench: $*" >&2; }

# row PART SETUP RUN SENT RECEIVED LOST RATE MEDIAN P99 PUB_CPU SUB_CPU
row() { local IFS=$'\t'; echo "$*" >>"$rows"; }

# Adds the row of one Fast DDS pub/sub pair from their two result lines.
fastdds_row() {  # fastdds_row PART SETUP RUN OUTPUT
  local pub sub sent frames rate
  pub=$(grep 'dds_bench pub:' <<<"$4")
  sub=$(grep 'dds_bench sub:' <<<"$4")
  if [ -z "$pub" ] || [ -z "$sub" ]; then
    log "$1 $2 run $3: no result (output below)"
    echo "$4" >&2
    row "$1" "$2" "$3" - - - - - - - -
    return
  fi
  sent=$(kv sent "$pub")
  frames=$(kv frames "$sub")
  rate=$(kv rate_hz "$sub")
  [ "$frames" -lt 10 ] && rate=-  # a few frames in a burst make no rate
  row "$1" "$2" "$3" "$sent" "$frames" $((sent - frames)) "$rate" \
    "$(kv latency_median_ms "$sub")" "$(kv latency_p99_ms "$sub")" "$(kv cpu_pct "$pub")" \
    "$(kv cpu_pct "$sub")"
}

# A Fast DDS pair in one private loopback namespace.
one_host_pair() {  # one_host_pair COMMON_ARGS PUB_ARGS SUB_ARGS
  timeout $((duration + max_duration + 120)) "$repo/tests/isolated.sh" bash -c \
    "'$bench' $1 sub $3 & '$bench' $1 pub $2; wait" 2>&1
}

stream_one_host() {  # stream_one_host TRANSPORT RUN
  log "1. RGB-D stream, one host, $1, run $2 ($duration s)"
  fastdds_row stream "one host, $1" "$2" \
    "$(one_host_pair "--transport $1 --payload rgbd --qos camera" "--rate 30 --duration $duration" "")"
}

max_fastdds() {  # max_fastdds TRANSPORT QOS RUN
  log "2. maximum rate, Fast DDS $1 $2, run $3 ($max_duration s)"
  fastdds_row max "Fast DDS $1 $2" "$3" \
    "$(one_host_pair "--transport $1 --payload single --qos $2" \
      "--rate 0 --duration $max_duration" "")"
}

# ddsperf's subscriber prints one line a second: "... size S total N lost L delta D ...". The
# rate is taken between the second and the last-but-one line of the run, which skips the
# partial seconds at start and end.
ddsperf_rate() {  # ddsperf_rate FILE -> "RATE RECEIVED LOST"
  awk '/: gone/ { exit }
       / size [0-9]+ total / { if ($6 == 0) next; n++; t[n] = $2; c[n] = $6; lost = $8 }
       END { if (n >= 4) printf "%.2f %d %d\n", (c[n-1] - c[2]) / (t[n-1] - t[2]), c[n], lost;
             else print "0 0 0" }' "$1"
}

cpu_pct() {  # cpu_pct FILE: /usr/bin/time's "user:sys:elapsed" -> % of one core over the life
  [ -s "$1" ] || { echo -; return; }
  awk -F: 'END { if ($3 > 0) printf "%.1f", 100 * ($1 + $2) / $3; else print "-" }' "$1"
}

# timed FILE CMD...: runs CMD, its CPU and wall time into FILE where /usr/bin/time exists.
timed() {
  local out=$1
  shift
  if [ -x /usr/bin/time ]; then /usr/bin/time -f %U:%S:%e -o "$out" "$@"; else "$@"; fi
}
export -f timed

max_ddsperf() {  # max_ddsperf RUN LABEL [CYCLONE_CONFIG]
  log "2. maximum rate, $2, run $1 ($max_duration s)"
  rm -f "$tmp"/ddsperf.*
  local config=(env -u CYCLONEDDS_URI)
  [ -n "${3:-}" ] && config=(env "CYCLONEDDS_URI=file://$3")
  # Both ends in one private namespace, as the Fast DDS pairs.
  timeout $((max_duration + 60)) "${config[@]}" "$repo/tests/isolated.sh" bash -c \
    "timed $tmp/ddsperf.subtime ddsperf -i $ROS_DOMAIN_ID -D $((max_duration + 4)) sub \
       >$tmp/ddsperf.sub 2>&1 &
     sleep 1
     timed $tmp/ddsperf.pubtime ddsperf -i $ROS_DOMAIN_ID -D $max_duration pub size 1555200 \
       >$tmp/ddsperf.pub 2>&1
     wait" >/dev/null 2>&1
  local rate received lost
  read -r rate received lost < <(ddsperf_rate "$tmp/ddsperf.sub")
  row max "$2" "$1" - "$received" "$lost" "$rate" - - \
    "$(cpu_pct "$tmp/ddsperf.pubtime")" "$(cpu_pct "$tmp/ddsperf.subtime")"
}

# Two hosts: network namespaces joined by a veth pair, addresses that exist only inside them.
make_hosts() {
  ip netns add "$sensor_ns" && ip netns add "$slam_ns" || return 1
  ip link add vbs$$ type veth peer name vbl$$ || return 1
  ip link set vbs$$ netns "$sensor_ns" && ip link set vbl$$ netns "$slam_ns" || return 1
  local side
  for side in "$sensor_ns vbs$$ 10.78.0.1" "$slam_ns vbl$$ 10.78.0.2"; do
    set -- $side
    ip -n "$1" link set lo up
    ip -n "$1" addr add "$3/24" dev "$2"
    ip -n "$1" link set "$2" up multicast on
    ip -n "$1" route add 224.0.0.0/4 dev "$2"
  done
}

# Loss is drawn per packet on the wire, at the veth's ingress (before IP reassembly): a 64 KB
# RTPS datagram is about 44 fragments at MTU 1500, and losing one loses the datagram, as on a
# lossy Wi-Fi link. (An input-hook rule, as in tests/two_hosts, sees reassembled datagrams.)
# "lossfrag" adds the kernel tuning of docs/deployment.md: incomplete datagrams are given up
# after 3 s instead of 30 s, and may hold 128 MB instead of 4 MB.
# "delay" holds every packet leaving over the veth for 100 +- 20 ms (what netem delay 100ms 20ms
# would do; tests/two_hosts/netdelay.cc); "wifi" is that delay with the tuned loss.
shape() {  # shape: applies $shape_kind (clean, loss, lossfrag, delay, wifi, rate) to new hosts
  local side permille
  permille=$(awk -v p="$loss" 'BEGIN { printf "%d", p * 10 + 0.5 }')
  for side in "$sensor_ns vbs$$" "$slam_ns vbl$$"; do
    set -- $side
    if [ "$shape_kind" = delay ] || [ "$shape_kind" = wifi ]; then
      ip netns exec "$1" iptables-nft -t mangle -A POSTROUTING -o "$2" -j NFQUEUE --queue-num 7 \
        --queue-bypass || return 1
      ip netns exec "$1" "$bin/evoloop-netdelay" --queue 7 --delay-ms 100 --jitter-ms 20 \
        2>/dev/null &
    fi
    if [ "$shape_kind" = lossfrag ] || [ "$shape_kind" = wifi ]; then
      ip netns exec "$1" sysctl -q -w net.ipv4.ipfrag_time=3 net.ipv4.ipfrag_high_thresh=134217728 ||
        return 1
    fi
    case $shape_kind in
      loss|lossfrag|wifi)
        ip netns exec "$1" nft add table netdev dds_bench &&
          ip netns exec "$1" nft add chain netdev dds_bench in \
            "{ type filter hook ingress device $2 priority 0; }" &&
          ip netns exec "$1" nft add rule netdev dds_bench in numgen random mod 1000 \
            '<' "$permille" drop || return 1 ;;
      rate)
        tc -n "$1" qdisc add dev "$2" root tbf rate "$rate_limit" burst 1mb latency 100ms ||
          return 1 ;;
    esac
  done
}

# Fresh hosts for every run: fragments that a lossy run left in the kernel's reassembly queue
# (held up to ipfrag_time) would otherwise cost the next run frames.
stream_two_hosts() {  # stream_two_hosts LINK_KIND LABEL RUN
  shape_kind=$1
  if ! make_hosts || ! shape; then
    log "cannot make or shape the two hosts ($2)"
    row stream "two hosts, $2" "$3" - - - - - - - -
    remove_hosts
    return
  fi
  log "3. RGB-D stream, two hosts, $2, run $3 ($duration s)"
  local common="--transport udp --payload rgbd --qos camera" out
  out=$(
    # Until the publisher is done: a stalled link may come back.
    timeout $((duration + 120)) ip netns exec "$slam_ns" "$bench" $common sub \
      --idle $((duration + 5)) --timeout $((duration + 60)) 2>&1 &
    sub=$!
    timeout $((duration + 120)) ip netns exec "$sensor_ns" "$bench" $common pub --rate 30 --timeout 15 \
      --duration "$duration" 2>&1
    wait $sub
  )
  fastdds_row stream "two hosts, $2" "$3" "$out"
  remove_hosts
}

load() { cut -d' ' -f1-3 /proc/loadavg; }
start_load=$(load)
for run in $(seq 1 "$repeat"); do
  if [[ $parts == *1* ]]; then
    stream_one_host shm "$run"
    stream_one_host udp "$run"
  fi
  if [[ $parts == *2* ]]; then
    max_fastdds udp keepall "$run"
    if [ "$have_ddsperf" = 1 ]; then
      max_ddsperf "$run" "ddsperf UDP keepall"
      max_ddsperf "$run" "ddsperf UDP keepall tuned" "$here/cyclonedds_udp_tuned.xml"
    fi
    max_fastdds shm keepall "$run"
    max_fastdds udp camera "$run"
    max_fastdds shm camera "$run"
  fi
done
[[ $parts != *2* ]] || [ "$have_ddsperf" = 1 ] ||
  log "ddsperf not found (Cyclone DDS tools): no ddsperf rows"

if [[ $parts != *3* ]]; then
  :
elif [ "$(id -u)" -ne 0 ]; then
  log "3. two hosts: REFUSED: creating network namespaces and veth pairs needs root;" \
    "the one-host parts ran. Run again as root for the two-host part."
else
  for run in $(seq 1 "$repeat"); do
    stream_two_hosts clean "clean veth" "$run"
    stream_two_hosts loss "${loss} % packet loss each way (nftables)" "$run"
    stream_two_hosts lossfrag "${loss} % packet loss, ipfrag tuned" "$run"
    stream_two_hosts delay "100 +- 20 ms each way (evoloop-netdelay)" "$run"
    stream_two_hosts wifi "100 +- 20 ms and ${loss} % loss each way, ipfrag tuned" "$run"
    [ -n "$rate_limit" ] && stream_two_hosts rate "${rate_limit} each way (tbf)" "$run"
  done
fi
end_load=$(load)

# The table. A Fast DDS maximum-rate row also gives its ratio to ddsperf's rates of the same
# run, with Cyclone's defaults and tuned as Fast DDS is (bench/cyclonedds_udp_tuned.xml). Only
# "udp keepall" is like for like; the other rows' ratios are for reference.
echo
echo "DDS transport, $(date +%F), $(nproc) cores, load average $start_load at start, $end_load at end"
echo
echo "| part | setup | run | sent | received | lost | frames/s | median ms | p99 ms | pub CPU % | sub CPU % | / ddsperf | / ddsperf tuned |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
awk -F'\t' '
  function ratio(rate, ref) { return (ref > 0 && rate != "-") ? sprintf("%.2f", rate / ref) : "-" }
  { line[NR] = $0
    if ($2 == "ddsperf UDP keepall") plain[$3] = $7
    if ($2 == "ddsperf UDP keepall tuned") tuned[$3] = $7 }
  END {
    for (i = 1; i <= NR; i++) {
      split(line[i], f, "\t")
      r1 = "-"; r2 = "-"
      if (f[1] == "max" && f[2] !~ /^ddsperf/) { r1 = ratio(f[7], plain[f[3]]); r2 = ratio(f[7], tuned[f[3]]) }
      printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n",
        f[1], f[2], f[3], f[4], f[5], f[6], f[7], f[8], f[9], f[10], f[11], r1, r2
    }
  }' "$rows"
