# lutra bench (frame stage), lutra error and lutra report at tiny sizes: outputs, fields, cache reuse,
# and bad flags.
. "$(dirname "$0")/lib.sh"
command -v python3 >/dev/null 2>&1 && PY=1 || PY=0

# ---- bench --stage frame ----
expect_out "bench frame tiny" '^chart32 +si-u16 +scalar +1 ' \
  "$LUTRA" bench --paths si-u16,fis --spp 1 --frames 2 --warmup 0 --rounds 2 --threads 1 --simd scalar --size 64x36 \
  --json "$T/b.json"
if [ "$PY" = 1 ]; then
  if python3 - "$T/b.json" >"$T/py" 2>&1 <<'PYEOF'
import json, sys
j = json.load(open(sys.argv[1]))
assert j["schema"] == "lutra-bench/2", j.get("schema")
assert j["lutra"]["machine"]["arch"] and j["lutra"]["revision"] and j["lutra"]["environment"] == "studio", j["lutra"]
rows = j["results"]
assert isinstance(rows, list) and len(rows) == 2, rows
for r in rows:
    for k in ("scene", "path", "threads", "simd", "width", "height", "frames", "median_ms", "min_ms", "max_ms", "mpix_s", "stages"):
        assert k in r, k
    for k in ("vertex", "bin", "raster", "shade"):
        assert k in r["stages"], k
    assert r["width"] == 64 and r["height"] == 36 and r["frames"] == 2
    assert r["min_ms"] <= r["median_ms"] <= r["max_ms"]
assert {r["path"] for r in rows} == {"si-u16", "fis"}
PYEOF
  then pass "bench json fields"; else fail "bench json fields" "$(cat "$T/py")"; fi
  expect_ok "bench json parses" python3 -m json.tool "$T/b.json"
else
  skip "bench json fields" "no python3"
fi
expect_fail "bench bad path" "unknown path 'si-u12'" "$LUTRA" bench --paths si-u12
expect_fail "bench bad threads" "--threads: 'x' is not an integer" "$LUTRA" bench --threads x
expect_fail "bench bad simd" "simd" "$LUTRA" bench --simd mmx
expect_fail "bench bad stage" "stage" "$LUTRA" bench --stage shade

# ---- error ----
E="$T/errdir"
expect_out "error renders the reference" '^reference: rendered ' \
  "$LUTRA" error --size 48x27 --reference-spp 2 --spp 1 --out "$E" --cache "$T/cache" --json "$E/e.json" --threads 2 --lspec-size 32
expect_out "error reuses the cache" '^reference: cached ' \
  "$LUTRA" error --size 48x27 --reference-spp 2 --spp 1 --out "$E" --cache "$T/cache" --json "$E/e.json" --threads 2 --lspec-size 32
if [ "$PY" = 1 ]; then
  if python3 - "$E/e.json" "$E" >"$T/py" 2>&1 <<'PYEOF'
import json, os, sys
j = json.load(open(sys.argv[1]))
for k in ("schema", "lutra", "width", "height", "reference", "parts", "paths"):
    assert k in j, k
assert j["schema"] == "lutra-error/2" and j["lutra"]["scene"] == "chart" and j["lutra"]["machine"]["threads"] == 2
assert j["reference"]["cached"] is True and j["reference"]["spp"] == 2
parts = {p["part"] for p in j["parts"]}
assert {"split-sum", "quantization", "reduction", "ref-noise"} <= parts, parts
assert len(j["paths"]) >= 6, len(j["paths"])
for p in j["parts"] + j["paths"]:
    for k in ("pixels", "rmse", "psnr", "max", "p99"):
        assert k in p, k
    assert p["pixels"] > 0
for p in j["paths"]:
    for f in (p["heat_exr"], p["heat_png"], p["image"]):
        assert os.path.exists(os.path.join(sys.argv[2], f)), f
# as a viewer sees it: display PSNR and MRE on every row, the chart's grid pooled exactly
for p in j["parts"] + j["paths"]:
    d = p["display"]
    assert p["display_psnr"] == d["display_psnr"] and p["mean_rel_error"] == d["mean_rel_error"]
    assert d["pixels"] == p["pixels"], (d["pixels"], p["pixels"])  # the same covered pixels
    assert len(d["rows"]) == 7 and len(d["cols"]) == 7 and len(d["cells"]) == 49
    assert sum(r["pixels"] for r in d["rows"]) == d["pixels"] == sum(c["pixels"] for c in d["cols"])
    for r in range(7):
        assert d["rows"][r]["pixels"] == sum(d["cells"][r * 7 + c]["pixels"] for c in range(7))
    assert p["mean_rel_error"] is None or p["mean_rel_error"] >= 0
ref = j["reference"]
for k in ("noise_psnr", "noise_display_psnr", "noise_mean_rel_error", "noise_display"):
    assert k in ref, k
assert all("within_reference_noise" in p for p in j["paths"])
# the noise estimate is the seeds' difference + 3.01 dB
rn = [p for p in j["parts"] if p["part"] == "ref-noise"][0]
assert abs(ref["noise_display_psnr"] - (rn["display_psnr"] + 3.0103)) < 1e-3, (ref["noise_display_psnr"], rn["display_psnr"])
# si-u16 and si-f32 differ by quantization only: within a few dB of each other as a viewer sees them
ps = {p["path"]: p for p in j["paths"]}
assert abs(ps["si-u16"]["display_psnr"] - ps["si-f32"]["display_psnr"]) < 3
PYEOF
  then pass "error json fields and heat maps"; else fail "error json fields and heat maps" "$(cat "$T/py")"; fi
else
  skip "error json fields and heat maps" "no python3"
fi
expect_out "error --by-sphere prints the grid" '^col ' \
  "$LUTRA" error --size 48x27 --reference-spp 2 --spp 1 --out "$E" --cache "$T/cache" --threads 2 --lspec-size 32 \
  --paths si-u16 --by-sphere
expect_out "error --by-sphere prints the reference's noise grid" "^the reference's own noise" \
  "$LUTRA" error --size 48x27 --reference-spp 2 --spp 1 --out "$E" --cache "$T/cache" --threads 2 --lspec-size 32 \
  --paths si-u16 --by-sphere
expect_fail "error bad path" "unknown path 'nope'" "$LUTRA" error --paths nope
expect_fail "error bad spp" "reference-spp" "$LUTRA" error --reference-spp 0
expect_fail "error bad size" "size" "$LUTRA" error --size 0x9

# ---- report ----
R="$T/rep"
expect_out "report quick" '^wrote .*index.html' \
  "$LUTRA" report -o "$R" --quick --size 48x27 --cache "$T/cache" --threads 2 --lspec-size 32 --models reduced,original
grep -q '<h2>Diffuse variants</h2>' "$R/index.html" && grep -q 'src="model-reduced-si-f32.png"' "$R/index.html" && [ -s "$R/model-original-si-f32.png" ] \
  && pass "report --models: the variants' table and images" || fail "report --models: the variants' table and images"
if [ "$PY" = 1 ]; then
  if python3 - "$R" >"$T/py" 2>&1 <<'PYEOF'
import csv, os, sys
from html.parser import HTMLParser
d = sys.argv[1]
VOID = {"img", "meta", "br", "hr", "link", "input", "col", "source"}
class P(HTMLParser):
    def __init__(s):
        super().__init__(); s.stack = []; s.refs = []; s.bad = []
    def handle_starttag(s, t, a):
        if t not in VOID: s.stack.append(t)
        s.refs += [v for k, v in a if k in ("src", "href")]
    def handle_endtag(s, t):
        if t in VOID: return
        if s.stack and s.stack[-1] == t: s.stack.pop()
        else: s.bad.append(t)
p = P(); p.feed(open(os.path.join(d, "index.html")).read()); p.close()
assert not p.stack and not p.bad, (p.stack, p.bad)
missing = [r for r in p.refs if not os.path.exists(os.path.join(d, r))]
assert not missing, missing
assert "pareto.svg" in p.refs and "trade.csv" in p.refs
rows = list(csv.DictReader(open(os.path.join(d, "trade.csv"))))
# quick: is, fis x spp {1,4}; si-f32/f16/u16/u8 x res {8,32}
assert len(rows) == 2 * 2 + 4 * 2 + sum(1 for r in rows if r["path"] == "si-fixed"), len(rows)
for k in ("path", "spp", "res", "format", "table_bytes", "ms_median", "psnr", "rmse", "max", "p99"):
    assert k in rows[0], k
for r in rows:
    assert float(r["ms_median"]) > 0
    assert os.path.exists(os.path.join(d, r["image"])) and os.path.exists(os.path.join(d, r["heat"]))
assert open(os.path.join(d, "pareto.svg")).read().lstrip().startswith("<")
assert "pareto-si.svg" in p.refs
for r in rows:
    for k in ("display_psnr", "mean_rel_error", "within_reference_noise"):
        assert k in r, k
    assert r["within_reference_noise"] in ("0", "1")
html = open(os.path.join(d, "index.html")).read()
assert "reference's own noise" in html and "Where the error lives" in html
si = open(os.path.join(d, "pareto-si.svg")).read()
assert "<circle" in si and ">is<" not in si  # the si points alone
assert len(open(os.path.join(d, "lut-error.csv")).read().splitlines()) > 1
PYEOF
  then pass "report html, links, csv"; else fail "report html, links, csv" "$(cat "$T/py")"; fi
else
  skip "report html, links, csv" "no python3"
fi
if command -v xmllint >/dev/null 2>&1; then
  expect_ok "report svg is xml" xmllint --noout "$R/pareto.svg"
  expect_ok "report si svg is xml" xmllint --noout "$R/pareto-si.svg"
else
  skip "report svg is xml" "no xmllint"
fi
expect_fail "report needs -o" "-o DIR" "$LUTRA" report
expect_fail "report bad res" "res-list" "$LUTRA" report -o "$T/x" --res-list 1
expect_fail "report bad spp list" "spp-list" "$LUTRA" report -o "$T/x" --spp-list a

# lutra error --models: the diffuse variants against is --model original (issue 19)
expect_out "error --models compares the diffuse variants" '^bound +[0-9.]+' "$LUTRA" error --models reduced,bound --size 48x27 --reference-spp 2 --no-noise --cache "$T/mcache" -o "$T/merr" --quiet
[ -s "$T/merr/model-bound-si-f32.png" ] && pass "error --models writes one image per variant" || fail "error --models writes one image per variant"
expect_fail "error --models unknown variant" "unknown diffuse model 'exact'" "$LUTRA" error --models reduced,exact
