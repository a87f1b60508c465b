#!/bin/sh
# Runs test programs and ends with one line "N passed, N failed" (", N skipped" when any).
# Usage: tests/run.sh "RUN-PREFIX" prog... ; a prog ending in .sh is a CLI test script.
# cmocka suites are read from their "[  PASSED  ]" / "[  FAILED  ]" / "[  SKIPPED ]" lines;
# CLI scripts print "PASS name" / "FAIL name" / "SKIP name". A program that dies without a
# summary, or exits non-zero with no failure counted, counts as one failure.
run=$1; shift
# qemu-user 7.2 with the old cross libc under /usr/<triple> (-L /usr/...) hangs in
# pthread_create; Debian multiarch's libc6:<arch> works, so drop such a -L.
case "$run" in *qemu*"-L /usr/"*)
  echo "run.sh: dropping '-L /usr/...' from '$run' (that cross libc hangs in pthread_create under qemu; multiarch libc is used)"
  run=$(echo "$run" | sed 's# -L /usr/[^ ]*##') ;;
esac
pass=0; fail=0; skip=0; failed_names=""
log=$(mktemp)
for t in "$@"; do
  [ -e "$t" ] || continue
  name=$(basename "$t")
  case "$t" in
    *.sh) sh "$t" >"$log" 2>&1; rc=$? ;;
    *) $run "$t" >"$log" 2>&1; rc=$? ;;
  esac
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
    echo "---- $name (exit $rc) ----"; tail -n 40 "$log"
  else
    grep -E '^\[  SKIPPED \]|^SKIP ' "$log" | sed "s/^/$name: /"
    echo "$name: $p passed${s:+, $s skipped}" | sed 's/, 0 skipped//'
  fi
done
rm -f "$log"
[ -n "$failed_names" ] && echo "failed:$failed_names"
if [ "$skip" -gt 0 ]; then echo "$pass passed, $fail failed, $skip skipped"; else echo "$pass passed, $fail failed"; fi
[ "$fail" -eq 0 ]
