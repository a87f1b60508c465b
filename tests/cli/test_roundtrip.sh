# Round trips where lutra has a writer for what it reads: every built-in scene and every file in
# scenes/, written by `dump scene`, parses again and writes the same text (a fixed point after one
# step: float formatting round-trips exactly); a framebuffer dump's sidecar reads back as written.
. "$(dirname "$0")/lib.sh"
SRC=$(cd "$(dirname "$0")/../.." && pwd)
export LUTRA_DATA="$DATA"
roundtrip() { # NAME SCENE (written to $T: its mesh and environment paths are $data/ or absolute)
  n=$1
  if ! "$LUTRA" dump scene "$2" -o "$T/$n.1.scene" 2>"$T/err"; then
    if [ ! -d "$DATA/meshes" ]; then skip "round trip $n" "no shared data at $DATA"; return; fi
    fail "round trip $n" "dump scene $2: $(head -1 "$T/err")"; return
  fi
  if ! "$LUTRA" dump scene "$T/$n.1.scene" -o "$T/$n.2.scene" 2>"$T/err"; then
    fail "round trip $n" "the written scene does not parse: $(head -1 "$T/err")"; return
  fi
  # line 1 names the scene after its file; the rest must be identical
  tail -n +2 "$T/$n.1.scene" > "$T/a"; tail -n +2 "$T/$n.2.scene" > "$T/b"
  if cmp -s "$T/a" "$T/b"; then pass "round trip $n"
  else fail "round trip $n" "dump scene of its own output differs"; diff "$T/a" "$T/b" | head -5 | sed 's/^/  | /'; fi
}
for b in chart extremes bunny dragon; do roundtrip "$b" "$b"; done
for f in "$SRC"/scenes/*.scene; do roundtrip "file-$(basename "$f" .scene)" "$f"; done
# a scene at the edges of every range (scale 1e-6 is stored as 9.99999997e-07, which must parse)
printf 'size 1 16384\ncull none\ncamera eye 1e6 -1e6 1e6 target -1e6 1e6 -1e6 up 0 0 1 fov 1e-5 near 0.1 far 1e6\nmaterial m rho 0 1 0.5 roughness 1 reflectivity 0.99 edgetint 1\nmesh s sphere 4096\nmesh p plane 1024\ninstance s m translate 1e6 -1e6 0 rotate 36000 -36000 0.001 scale 1e-6 1e6 -1e-6\ninstance p m scale 1e-6\n' > "$T/edges.scene"
roundtrip edges "$T/edges.scene"
# the sidecar: what dump pattern writes, dump info reads back
for f in rgb565 rgba8888 rgba16f; do
  "$LUTRA" dump pattern --format $f --size 7x5 --stride 64 --exposure -1.5 -o "$T/p_$f.raw" 2>/dev/null
  expect_out "sidecar round trip $f" "^stride: +64 bytes" "$LUTRA" dump info "$T/p_$f.raw"
done
