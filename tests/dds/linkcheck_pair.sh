#!/usr/bin/env bash
# Sends full-size RGB-D frames from one link-check participant to another and succeeds only when
# the receiver got every frame intact and the sender saw every one acknowledged.
# usage: linkcheck_pair.sh RECEIVER SENDER [COUNT]   (RECEIVER, SENDER: executables in $EVOLOOP_BIN)
set -u
receiver=$EVOLOOP_BIN/$1
sender=$EVOLOOP_BIN/$2
count=${3:-30}
"$receiver" receive --count "$count" --timeout 60 &
receiver_pid=$!
"$sender" send --count "$count" --rate 30 --timeout 30
sender_rc=$?
wait "$receiver_pid"
receiver_rc=$?
echo "linkcheck_pair: $2 -> $1: sender exit $sender_rc, receiver exit $receiver_rc"
[ "$sender_rc" -eq 0 ] && [ "$receiver_rc" -eq 0 ]
