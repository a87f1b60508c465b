# Helpers for CLI test scripts (sourced). Each check prints PASS/FAIL/SKIP lines that
# tests/run.sh counts. $LUTRA is the binary under test.
: "${LUTRA:?LUTRA must name the lutra binary}"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
DATA=${LUTRA_DATA:-$(cd "$(dirname "$0")/../../.." && pwd)/shared/data}

pass() { echo "PASS $1"; }
fail() { echo "FAIL $1"; shift; [ $# -gt 0 ] && echo "  $*"; }
skip() { echo "SKIP $1: $2"; }

# expect_ok NAME CMD... : the command exits 0
expect_ok() { n=$1; shift; if "$@" >"$T/out" 2>"$T/err"; then pass "$n"; else fail "$n" "exit $? from: $*"; sed 's/^/  | /' "$T/err" | head -20; fi; }
# expect_fail NAME PATTERN CMD... : exits non-zero (not by a signal) and stderr matches PATTERN
expect_fail() {
  n=$1; pat=$2; shift 2
  "$@" >"$T/out" 2>"$T/err"; rc=$?
  if [ "$rc" -eq 0 ]; then fail "$n" "expected failure, got exit 0 from: $*"
  elif [ "$rc" -ge 128 ]; then fail "$n" "killed by signal $((rc - 128)): $*"
  elif ! grep -q -E -- "$pat" "$T/err"; then fail "$n" "stderr does not match /$pat/"; sed 's/^/  | /' "$T/err" | head -5
  else pass "$n"; fi
}
# expect_out NAME PATTERN CMD... : exits 0 and stdout matches PATTERN
expect_out() {
  n=$1; pat=$2; shift 2
  if ! "$@" >"$T/out" 2>"$T/err"; then fail "$n" "exit non-zero from: $*"; sed 's/^/  | /' "$T/err" | head -5
  elif ! grep -q -E -- "$pat" "$T/out"; then fail "$n" "stdout does not match /$pat/"; sed 's/^/  | /' "$T/out" | head -5
  else pass "$n"; fi
}
