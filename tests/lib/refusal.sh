# The shell tests' shared checks, sourced by them (`. "$(dirname "${BASH_SOURCE[0]}")/../lib/refusal.sh"`).
# A test sets failures=0 first, counts each failed check there and exits non-zero at its
# end if any failed, so that one run reports every failure, not only the first.

# fail WHAT...: one failed check, named on stdout.
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# refuses WHAT ARGS...: `$CURIOUS ARGS...` is refused as bad input is (docs: one line,
# never a crash): it exits non-zero with exactly one line on stderr, that line mentions
# WHAT (grep -i: a basic regular expression, any case), and stdout is empty. Needs CURIOUS
# and TMP; leaves the output in $TMP/out and $TMP/err.
refuses() {
  local what=$1
  shift
  "$CURIOUS" "$@" >"$TMP/out" 2>"$TMP/err"
  local rc=$? lines
  lines=$(wc -l <"$TMP/err")
  if [ "$rc" -eq 0 ]; then
    fail "'$*' exited 0"
  elif [ "$lines" -ne 1 ]; then
    fail "'$*' printed $lines lines on stderr: $(cat "$TMP/err")"
  elif ! grep -qi -- "$what" "$TMP/err"; then
    fail "'$*': the error does not mention '$what': $(cat "$TMP/err")"
  elif [ -s "$TMP/out" ]; then
    fail "'$*' printed on stdout: $(cat "$TMP/out")"
  else
    echo "ok: $* -> $(cat "$TMP/err")"
  fi
}
