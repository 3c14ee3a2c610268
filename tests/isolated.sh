#!/usr/bin/env bash
# Runs a command in a private network namespace that has only loopback (with a multicast route,
# so DDS discovery works unchanged). Nothing the test sends can leave it, and tests running side
# by side cannot discover each other. As root the namespace is made directly; otherwise inside a
# user namespace. Where neither is allowed, the command runs with ROS_LOCALHOST_ONLY=1.
# usage: isolated.sh COMMAND [ARGS...]
set -u
setup='ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo'
if [ "$(id -u)" = 0 ]; then
  unshare_args=(--net)
else
  unshare_args=(--net --map-root-user)
fi
if unshare "${unshare_args[@]}" true 2>/dev/null; then
  exec unshare "${unshare_args[@]}" bash -c "$setup && exec \"\$@\"" isolated "$@"
fi
echo "isolated.sh: no network namespace here; running on 127.0.0.1 only" >&2
export ROS_LOCALHOST_ONLY=1
exec "$@"
