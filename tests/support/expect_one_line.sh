# Sourced by the bad-input scripts. expect EXIT_CODE PATTERN COMMAND...: the command must exit
# with EXIT_CODE and print exactly one line matching PATTERN (no stack dump, no hang: it gets
# EXPECT_TIMEOUT seconds, default 30). Counts failures in $failures.
failures=0
expect() {
  local want=$1 pattern=$2
  shift 2
  local out rc lines
  out=$(timeout "${EXPECT_TIMEOUT:-30}" "$@" 2>&1 </dev/null)
  rc=$?
  lines=$(printf '%s\n' "$out" | grep -c .)
  if [ "$rc" -ne "$want" ] || [ "$lines" -ne 1 ] || ! grep -q -- "$pattern" <<<"$out"; then
    echo "FAIL: $* -> exit $rc (want $want), $lines line(s), pattern '$pattern':"
    printf '%s\n' "$out" | head -n 5 | sed 's/^/    /'
    failures=$((failures + 1))
  else
    echo "ok: $* -> $out"
  fi
}
