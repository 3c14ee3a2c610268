#!/usr/bin/env bash
# launch_scripts/make-certs is idempotent and refuses bad options; a participant given missing,
# broken or mismatched security files stops with exactly one error line and exit code 1, never a
# crash or a Fast DDS log cascade.
# usage: security_errors.sh SOURCE_DIR   (EVOLOOP_BIN: the executables)
set -u
root=$1
bin=$EVOLOOP_BIN
make=$root/launch_scripts/make-certs
source "$root/tests/support/expect_one_line.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# Made once, then again: nothing changes.
"$make" --out "$tmp/certs" >/dev/null || { echo "FAIL: make-certs"; exit 1; }
before=$(cd "$tmp/certs" && find . -type f -exec md5sum {} + | sort)
expect 0 "is up to date" "$make" --out "$tmp/certs"
after=$(cd "$tmp/certs" && find . -type f -exec md5sum {} + | sort)
if [ "$before" != "$after" ]; then
  echo "FAIL: a second make-certs changed files"
  failures=$((failures + 1))
fi
# A lost permissions signature is made again, the rest kept.
rm "$tmp/certs/base/permissions.p7s"
expect 0 "made in .*: base permissions$" "$make" --out "$tmp/certs"
# A set copied without the CA key (as on a robot): no new CA behind the user's back.
cp -r "$tmp/certs" "$tmp/copied" && rm -r "$tmp/copied/private"
expect 1 "has a CA certificate but not its key" "$make" --out "$tmp/copied"
expect 2 "unknown option '--bogus'" "$make" --bogus
expect 1 "not a positive number" "$make" --out "$tmp/x" --days 0

"$make" --out "$tmp/other" >/dev/null || { echo "FAIL: make-certs"; exit 1; }
broken() {  # broken NAME: a copy of the good set to break
  rm -rf "$tmp/$1"
  cp -r "$tmp/certs" "$tmp/$1"
  echo "$tmp/$1"
}
d=$(broken garbage_cert); echo "not a certificate" >"$d/base/cert.pem"
e=$(broken other_ca_cert); cp "$tmp/other/base/cert.pem" "$tmp/other/base/key.pem" "$e/base/"
f=$(broken wrong_key); cp "$tmp/certs/slam/key.pem" "$f/base/key.pem"
g=$(broken tampered); sed -i 's/rt\/odom/rt\/cmd_vel/' "$g/base/permissions.p7s"
h=$(broken no_governance); rm "$h/governance.p7s"

base=("$bin/evoloop-base" --log-level error)
expect 1 "'/no-such-dir/ca.cert.pem' does not exist" "${base[@]}" --secure /no-such-dir
expect 1 "nobody/cert.pem' does not exist" "${base[@]}" --secure "$tmp/certs" --secure-role nobody
expect 1 "not a role name" "${base[@]}" --secure "$tmp/certs" --secure-role ../base
expect 2 "requires --secure\|needs --secure" "${base[@]}" --secure-role base
expect 1 "is not a PEM certificate" "${base[@]}" --secure "$d"
expect 1 "outside the domains the DDS-Security documents cover" "${base[@]}" --secure "$tmp/certs" --domain 231
expect 1 "is not valid with CA .*unable to get local issuer certificate" "${base[@]}" --secure "$e"
expect 1 "does not belong to certificate" "${base[@]}" --secure "$f"
expect 1 "permissions.p7s' is not an S/MIME document signed by this set's CA" "${base[@]}" --secure "$g"
expect 1 "governance.p7s' does not exist" "${base[@]}" --secure "$h"
expect 1 "is not a PEM certificate" "$bin/evoloop-ga" evolve --out "$tmp/run" --secure "$d" --secure-role base

echo "security_errors: $failures failure(s)"
[ "$failures" -eq 0 ]
