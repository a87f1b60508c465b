# The error catalogue, docs/errors.md, as a test: every entry "- `lutra ...` → N" followed by
# "  `MESSAGE`" is run in a folder holding the catalogue's fixtures (its ```sh fixtures block),
# and must exit with exactly N (not a signal) and print MESSAGE (a fixed string) on stderr.
# So an entry cannot go stale: changing a message or an exit code fails here until the catalogue
# says the same.
. "$(dirname "$0")/lib.sh"
SRC=$(cd "$(dirname "$0")/../.." && pwd)
CAT="$SRC/docs/errors.md"
[ -f "$CAT" ] || { fail "catalogue" "$CAT is missing"; exit 0; }
BIN=$(cd "$(dirname "$LUTRA")" && pwd)
[ "$(basename "$LUTRA")" = lutra ] || { ln -s "$LUTRA" "$T/lutra"; BIN=$T; }
mkdir "$T/fx"
# the fixtures block: between "```sh fixtures" and the next "```"
sed -n '/^```sh fixtures$/,/^```$/p' "$CAT" | sed '1d;$d' > "$T/fixtures.sh"
if (cd "$T/fx" && PATH="$BIN:$PATH" sh -e "$T/fixtures.sh") >"$T/fx.log" 2>&1; then pass "catalogue fixtures"
else fail "catalogue fixtures" "$(tail -3 "$T/fx.log")"; fi
# entries: a command line, then its message line
sed -n '/^- `lutra.*` → [0-9][0-9]*$/{
s/^- `\(.*\)` → \([0-9]*\)$/\2 \1/p
n
s/^  `\(.*\)`$/\1/p
}' "$CAT" > "$T/entries"
n=0
while IFS= read -r head && IFS= read -r msg; do
  n=$((n + 1))
  want=${head%% *}; cmd=${head#* }
  (cd "$T/fx" && PATH="$BIN:$PATH" timeout 120 sh -c "$cmd" >/dev/null 2>"$T/err"); rc=$?
  if [ "$rc" -ne "$want" ]; then fail "errors: $cmd" "exit $rc, the catalogue says $want"; sed 's/^/  | /' "$T/err" | head -3
  elif ! grep -q -F -- "$msg" "$T/err"; then fail "errors: $cmd" "stderr lacks: $msg"; sed 's/^/  | /' "$T/err" | head -3
  else pass "errors: $cmd"; fi
done < "$T/entries"
# the parse itself: a catalogue that silently lost its entries would pass everything above
[ "$n" -ge 80 ] && pass "catalogue has $n entries" || fail "catalogue has $n entries" "expected at least 80"
