#!/bin/sh
# Runs test programs and ends with one line "N passed, N failed" (", N skipped" when any).
# Usage: tests/run.sh "RUN-PREFIX" prog... ; a prog ending in .sh is a CLI test script.
# cmocka suites are read from their "[  PASSED  ]" / "[  FAILED  ]" / "[  SKIPPED ]" lines;
# CLI scripts print "PASS name" / "FAIL name" / "SKIP name". A program that dies without a
# summary, or exits non-zero with no failure counted, counts as one failure.
# LT_TEST_JOBS programs run at once (default: the online CPUs), because the suites are
# independent and the qemu and sanitizer runs are long; results print in argument order, each
# with its wall seconds. Every test writes only under its own mktemp names.
run=$1; shift
# qemu-user 7.2 with the old cross libc under /usr/<triple> (-L /usr/...) hangs in
# pthread_create; Debian multiarch's libc6:<arch> works, so drop such a -L.
case "$run" in *qemu*"-L /usr/"*)
  echo "run.sh: dropping '-L /usr/...' from '$run' (that cross libc hangs in pthread_create under qemu; multiarch libc is used)"
  run=$(echo "$run" | sed 's# -L /usr/[^ ]*##') ;;
esac
jobs=${LT_TEST_JOBS:-$(getconf _NPROCESSORS_ONLN 2>/dev/null || echo 1)}
case "$jobs" in '' | *[!0-9]* | 0) echo "run.sh: LT_TEST_JOBS must be a positive integer, not '$jobs'" >&2; exit 2 ;; esac
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

# one test: its output to dir/I.log, then "rc seconds" to dir/I.rc (written last: it marks done)
one() {
  i=$1 t=$2 t0=$(date +%s)
  case "$t" in
    *.sh) sh "$t" >"$dir/$i.log" 2>&1; rc=$? ;;
    *) $run "$t" >"$dir/$i.log" 2>&1; rc=$? ;;
  esac
  echo "$rc $(($(date +%s) - t0))" >"$dir/$i.tmp" && mv "$dir/$i.tmp" "$dir/$i.rc"
}

# start them in the background, at most $jobs at once (dash has no `wait -n`: poll the done
# markers), while the loop below prints each result in order as soon as it is done
n=0
for t in "$@"; do [ -e "$t" ] && n=$((n + 1)) && echo "$t" >"$dir/$n.name"; done
(
  i=0
  while [ "$i" -lt "$n" ]; do
    i=$((i + 1))
    while [ $((i - 1 - $(ls "$dir" | grep -c '\.rc$'))) -ge "$jobs" ]; do sleep 0.2; done
    one "$i" "$(cat "$dir/$i.name")" &
  done
  wait
) &

pass=0; fail=0; skip=0; failed_names=""
i=0
while [ "$i" -lt "$n" ]; do
  i=$((i + 1))
  while [ ! -e "$dir/$i.rc" ]; do sleep 0.2; done
  t=$(cat "$dir/$i.name"); name=$(basename "$t"); log="$dir/$i.log"
  read -r rc dt <"$dir/$i.rc"
  # cmocka's stdout and stderr interleave, so a summary may not start its line.
  p=$(grep -o '\[  PASSED  \] [0-9]* test' "$log" | tail -1 | tr -dc 0-9)
  f=$(grep -o '\[  FAILED  \] [0-9]* test' "$log" | tail -1 | tr -dc 0-9)
  s=$(grep -o '\[  SKIPPED \] [0-9]* test' "$log" | tail -1 | tr -dc 0-9)
  case "$t" in *.sh)
    p=$(grep -c '^PASS ' "$log"); f=$(grep -c '^FAIL ' "$log"); s=$(grep -c '^SKIP ' "$log") ;;
  esac
  p=${p:-0}; f=${f:-0}; s=${s:-0}
  if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then f=1; fi
  if [ "$p" -eq 0 ] && [ "$f" -eq 0 ] && [ "$s" -eq 0 ]; then f=1; fi
  pass=$((pass + p)); fail=$((fail + f)); skip=$((skip + s))
  if [ "$f" -ne 0 ]; then
    failed_names="$failed_names $name"
    echo "---- $name (exit $rc, $dt s) ----"; tail -n 40 "$log"
  else
    grep -E '^\[  SKIPPED \]|^SKIP ' "$log" | sed "s/^/$name: /"
    echo "$name: $p passed${s:+, $s skipped} ($dt s)" | sed 's/, 0 skipped//'
  fi
done
wait
[ -n "$failed_names" ] && echo "failed:$failed_names"
if [ "$skip" -gt 0 ]; then echo "$pass passed, $fail failed, $skip skipped"; else echo "$pass passed, $fail failed"; fi
[ "$fail" -eq 0 ]
