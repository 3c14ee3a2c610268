#!/usr/bin/env bash
# Runs a command in a private network namespace that has only loopback (with a multicast route,
# so DDS discovery works unchanged), and with a private /dev/shm. Nothing the test sends can
# leave it; tests running side by side cannot discover each other; and Fast DDS shared-memory
# ports and data-sharing segments left behind by a killed process (a test that SIGKILLs a peer
# on purpose, or a crash) die with the test instead of disturbing the next one. As root the
# namespaces are made directly; otherwise inside a user namespace. Where neither is allowed, the
# command runs with ROS_LOCALHOST_ONLY=1 and the host's /dev/shm.
# usage: isolated.sh COMMAND [ARGS...]
set -u
setup='ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo'
setup+=' && mount -t tmpfs -o mode=1777,size=4g evoloop-shm /dev/shm'
if [ "$(id -u)" = 0 ]; then
  unshare_args=(--net --mount)
else
  unshare_args=(--net --mount --map-root-user)
fi
if unshare "${unshare_args[@]}" true 2>/dev/null; then
  exec unshare "${unshare_args[@]}" bash -c "$setup && exec \"\$@\"" isolated "$@"
fi
echo "isolated.sh: no network namespace here; running on 127.0.0.1 only" >&2
export ROS_LOCALHOST_ONLY=1
exec "$@"
