#!/usr/bin/env bash
# A malformed IDL edit must stop the build with one error line naming the problem, from each of
# the two generators, as the build runs them: it must name the file and line of the typo.
# usage: idl_errors.sh SOURCE_DIR
set -u
src=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp "$src"/idl/*.idl "$tmp/"
# A typo in a field type, as a user might make it.
sed -i 's/builtin_interfaces::msg::Time stamp;/builtin_interfaces::msg::Tme stamp;/' "$tmp/std_msgs.idl"
failures=0

out=$("$src/cmake/run_fastddsgen.sh" "$tmp/fastddsgen.log" fastddsgen -cs -replace -typeros2 \
      -I "$tmp" -d "$tmp" "$tmp/std_msgs.idl" 2>&1)
rc=$?
if [ "$rc" -eq 0 ] || [ "$(grep -c . <<<"$out")" -ne 1 ] || ! grep -q "std_msgs.idl:11:" <<<"$out" ||
   grep -q "Exception" <<<"$out"; then
  echo "FAIL: fastddsgen -> exit $rc: $out"
  failures=$((failures + 1))
else
  echo "ok: fastddsgen -> $out"
fi

out=$(idlc -l c -t -x final -f case-sensitive -I "$tmp" -o "$tmp" "$tmp/std_msgs.idl" 2>&1)
rc=$?
if [ "$rc" -eq 0 ] || [ "$(grep -c . <<<"$out")" -ne 1 ] || ! grep -q "std_msgs.idl:11:" <<<"$out"; then
  echo "FAIL: idlc -> exit $rc: $out"
  failures=$((failures + 1))
else
  echo "ok: idlc -> $out"
fi
[ "$failures" -eq 0 ]
