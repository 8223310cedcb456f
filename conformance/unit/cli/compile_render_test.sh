#!/usr/bin/env bash
# mpshade compile and mpshade render (issue 5): golden output, options, exit codes, files written (and
# not written after an error). Usage: compile_render_test.sh PATH/TO/mpshade CASE  (run from the
# repository root: the paper shaders and golden files are read from there).
source "$(dirname "$0")/test_prologue.sh" "$@"
passes() { head -1 "$out" | sed -E 's/^# mpshade passes: ([0-9]+) passes.*/\1/'; }

golden=conformance/unit/select/golden
paper=corpus/shaders/paper

case "$case_name" in
  compile-paper-shaders-match-golden)
    for shader in marble celtic bump shiprockrot toon leaves; do
      run compile "$paper/$shader.isl"
      [[ $status -eq 0 ]] || fail "compile $shader exited $status"
      diff -u "$golden/$shader.passes" "$out" >"$work/diff" || { cat "$work/diff"; fail "$shader differs from its golden file"; }
    done ;;
  compile-precision-decides-the-clamps)
    run compile "$paper/marble.isl" --precision rgba8
    [[ $status -eq 0 && $(passes) -eq 11 ]] || fail "marble at rgba8: expected 11 passes (clamps are free)"
    run compile "$paper/marble.isl" --precision fp16
    [[ $status -eq 0 && $(passes) -eq 15 ]] || fail "marble at fp16: expected 15 passes"
    run compile "$paper/marble.isl" --target gl12 --precision fp32
    [[ $status -eq 0 && $(passes) -eq 15 ]] || fail "marble at fp32: expected 15 passes" ;;
  compile-explain-shows-ir-and-covers)
    run compile "$paper/marble.isl" --explain
    [[ $status -eq 0 ]] || fail "exited $status"
    grep -q '^# IR' "$out" || fail "no IR section"
    grep -q 'Lookup' "$out" || fail "IR does not show the lookup"
    grep -q '^# covers' "$out" || fail "no covers section"
    grep -q 'cost' "$out" || fail "covers show no costs"
    grep -q '^# mpshade passes: 15 passes' "$out" || fail "no pass list after the explanation" ;;
  compile-uniform-inputs-and-parameters)
    run compile "$paper/shiprockrot.isl" --frame 20
    # .32*(1 - cos(.08*frame)) at frame 20: .32*(1 - cos 1.6) = 0.329343847 (frame 0 gives 0)
    grep -q 'source=constant(0.329343847 0.329343847 0.329343847 0.329343847) blend=add(one,one)' "$out" \
      || fail "frame 20 does not reach the uniform expression"
    run compile "$paper/toon.isl" --param do=0
    [[ $status -eq 0 && $(passes) -eq 1 ]] || fail "toon with do=0 takes the empty branch: 1 pass"
    run compile "$paper/toon.isl" --param nosuch=1
    [[ $status -eq 1 ]] || fail "unknown --param exited $status"
    grep -q "no parameter 'nosuch'" "$err" || fail "error does not name the parameter"
    cat >"$work/p.isl" <<'ISL'
surface p(parameter color tint = color(.2, .4, .6, 1)) { FB = diffuse(); FB *= tint; }
ISL
    run compile "$work/p.isl" --explain
    [[ $status -eq 0 ]] || fail "parameter shader exited $status"
    grep -q 'hidden parameter 0: clamp(parameter colour) (line 1) = (0.2, 0.4, 0.6, 1)' "$out" \
      || fail "the parameter colour is not a hidden parameter" ;;
  compile-errors-name-the-line)
    printf 'surface s() {\n  FB = diffuse()\n}\n' >"$work/syntax.isl"
    run compile "$work/syntax.isl"
    [[ $status -eq 1 ]] || fail "syntax error exited $status"
    grep -q 'syntax.isl:[0-9]*:[0-9]*: error:' "$err" || fail "no file:line:col error"
    # isl+ math goes through a lookup table over the argument's range; log over [0, 1] has no finite table.
    printf 'surface s() {\n  FB = texture("noise");\n  FB = log(FB);\n}\n' >"$work/math.islp"
    run compile "$work/math.islp"
    [[ $status -eq 1 ]] || fail "isl+ log over [0, 1] exited $status"
    grep -q 'math.islp:3:3: error: log(x) is infinite at x = 0, inside the argument.s range \[0, 1\]' "$err" ||
      fail "no lowering error naming the range"
    printf 'surface s(parameter color k = 1) {\n  FB = texture("noise") * k;\n  FB = sqrt(FB);\n}\n' >"$work/math.islp"
    run compile "$work/math.islp"
    [[ $status -eq 1 ]] || fail "isl+ math on an unbounded value exited $status"
    grep -q 'math.islp:3:3: error: sqrt(x) of a varying value: .* unbounded' "$err" || fail "no range error" 
    { echo 'surface s() {'; echo 'FB = texture("noise");'
      for i in 1 2 3 4 5 6 7 8; do echo 'if (FB[0] > .5) {'; done
      echo 'FB = 0;'; for i in 1 2 3 4 5 6 7 8; do echo '}'; done; echo '}'; } >"$work/deep.isl"
    run compile "$work/deep.isl"
    [[ $status -eq 1 ]] || fail "too deep nesting exited $status"
    grep -q 'deep.isl:10:1: error: .*gl12 has 7' "$err" || fail "nesting error does not name the line and the limit"
    run compile "$work/missing.isl"
    [[ $status -eq 1 ]] || fail "missing file exited $status"
    [[ ! -s "$out" ]] || fail "a failed compile printed passes" ;;
  compile-lut-size-sets-the-tables)
    printf 'surface s() { FB = sqrt(texture("noise")); }\n' >"$work/lut.islp"
    run compile "$work/lut.islp" --lut-size 64
    [[ $status -eq 0 ]] || fail "compile --lut-size 64 exited $status"
    grep -q '^table 0 size=64 sqrt(x) on \[0, 1\]' "$out" || fail "--lut-size 64 does not size the table"
    run compile "$work/lut.islp" --precision rgba8
    grep -q '^table 0 size=256 ' "$out" || fail "rgba8 default is not 256"
    run compile "$work/lut.islp" --precision fp16
    grep -q '^table 0 size=1024 ' "$out" || fail "fp16 default is not 1024"
    for size in 16 32; do
      run render --shader "$work/lut.islp" --precision fp32 --lut-size $size --size 8x8 -o "$work/lut$size.exr" \
        --stats "$work/lut$size.json"
      [[ $status -eq 0 ]] || fail "render --lut-size $size exited $status"
    done
    # 16 more RGBA32F entries are 16 · 16 bytes more texture memory, all else equal.
    python3 - "$work/lut16.json" "$work/lut32.json" <<'PY' || fail "--lut-size does not reach the rendered table"
import json, sys
small, large = (json.load(open(path))["frame"]["texture_bytes"] for path in sys.argv[1:3])
assert large - small == 16 * 16, (small, large)
PY
    ;;
  compile-usage-errors-exit-2)
    run compile
    [[ $status -eq 2 ]] || fail "no FILE exited $status"
    run compile "$paper/marble.isl" --target gl99
    [[ $status -eq 2 ]] || fail "--target gl99 exited $status"
    run compile "$paper/marble.isl" --precision fp64
    [[ $status -eq 2 ]] || fail "--precision fp64 exited $status"
    run compile "$paper/marble.isl" --lut-size 1
    [[ $status -eq 2 ]] || fail "--lut-size 1 exited $status"
    run compile "$paper/marble.isl" --cost-model seconds
    [[ $status -eq 2 ]] || fail "--cost-model seconds exited $status"
    grep -q -- '--cost-model' "$err" || fail "error does not name --cost-model" ;;
  compile-cost-model-time-saves-a-lighting-value-used-twice)
    # diffuse() read twice: the passes model draws it twice (4 passes: diffuse, noise·0.5 blended onto it as one
    # modulated texture, diffuse added, isl's clamp; no texture variable); the time model draws it once, saves
    # it and restores it twice (6 passes, 1 texture variable, 1 lighting pass).
    run compile corpus/samples/diffuse_used_twice.isl
    [[ $status -eq 0 && $(passes) -eq 4 ]] || fail "passes model: expected 4 passes"
    [[ $(grep -c 'source=diffuse' "$out") -eq 2 ]] || fail "passes model: expected diffuse drawn twice"
    run compile corpus/samples/diffuse_used_twice.isl --cost-model time --explain
    [[ $status -eq 0 ]] || fail "--cost-model time exited $status"
    grep -q '^# mpshade passes: 6 passes, 1 texture variables' "$out" || fail "time model: expected 6 passes, 1 variable"
    [[ $(grep -c 'source=diffuse' "$out") -eq 1 ]] || fail "time model: expected diffuse drawn once"
    grep -q '^# one-pass variable light#[0-9]* (line 6), 2 uses: saved' "$out" || fail "--explain does not say it was saved"
    # Both programs compute the same image (fp32 texture variables store the value exactly).
    for model in passes time; do
      run render --shader corpus/samples/diffuse_used_twice.isl --geometry sphere --light distant:1,1,2 \
        --precision fp32 --size 32x32 \
        --cost-model $model -o "$work/$model.exr"
      [[ $status -eq 0 ]] || fail "render --cost-model $model exited $status"
    done
    run diff "$work/passes.exr" "$work/time.exr"
    grep -q '^maxabs   0 ' "$out" || fail "the two cost models render different images" ;;
  render-constant-colour-exact)
    printf 'surface c() { FB = color(.25, .5, .75, 1); }\n' >"$work/c.isl"
    run render --shader "$work/c.isl" --precision fp32 --size 16x16 -o "$work/c.exr"
    [[ $status -eq 0 ]] || fail "render exited $status"
    oiiotool "$work/c.exr" --printstats >"$work/stats" 2>&1 || fail "oiiotool cannot read the EXR"
    grep -q 'Stats Max: 0.250000 0.500000 0.750000 1.000000' "$work/stats" || { cat "$work/stats"; fail "wrong colour"; } ;;
  render-writes-stats-png-and-pass-dumps)
    printf 'surface t() {\n  FB = texture("ramp");\n  FB *= .5;\n  if (FB[0] > .25) {\n    FB += diffuse();\n  }\n}\n' \
      >"$work/t.isl"
    run render --shader "$work/t.isl" --light distant:0,0,1 --precision fp16 --size 32x32 -o "$work/t.exr" \
      --png "$work/t.png" --stats "$work/t.json" --dump-passes "$work/dump" --check-gl
    [[ $status -eq 0 ]] || fail "render exited $status"
    [[ -s "$work/t.exr" && -s "$work/t.png" && -s "$work/t.json" ]] || fail "missing output files"
    python3 - "$work/t.json" <<'PY' || fail "stats JSON lacks per-pass or frame fields"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["precision"] == "fp16" and s["width"] == 32
for p in s["passes"]:
    for key in ("pass", "kind", "file", "line", "pixels", "gpu_ms", "wall_ms"):
        assert key in p, key
assert [p["kind"] for p in s["passes"]] == ["geom", "clear", "copy", "geom", "copy"], s["passes"]
f = s["frame"]
for key in ("pass_count", "pixels", "mpix_filled", "mpix_per_second", "texture_bytes", "gpu_ms", "wall_ms"):
    assert key in f, key
assert f["pass_count"] == 5 and f["pixels"] > 0
PY
    [[ $(ls "$work/dump" | wc -l) -eq 5 ]] || fail "expected 5 pass dumps, got $(ls "$work/dump")"
    [[ -f "$work/dump/0000_pass000_line3.exr" ]] || fail "dump names do not carry pass number and line: $(ls "$work/dump")" ;;
  render-errors-leave-no-output)
    printf 'surface u() {\n  FB = diffuse();\n  FB *= texture("no_such_texture");\n}\n' >"$work/u.isl"
    run render --shader "$work/u.isl" --precision fp32 -o "$work/u.exr"
    [[ $status -eq 1 ]] || fail "unknown texture exited $status"
    grep -q 'u.isl:3: error: unknown texture "no_such_texture"' "$err" || fail "error does not name the line"
    [[ ! -e "$work/u.exr" ]] || fail "an output file was left behind"
    printf 'surface v() {\n  varying color a;\n  FB = diffuse();\n  FB *= texture("noise");\n  a = FB;\n  FB = specular(8);\n  FB += a;\n}\n' \
      >"$work/v.isl"
    run render --shader "$work/v.isl" --precision fp32 -o "$work/b.exr" --max-texture-mb 0.01
    [[ $status -eq 1 ]] || fail "over the texture budget exited $status"
    grep -q 'v.isl:5: .*over the limit of 1 MB (--max-texture-mb)' "$err" || fail "budget error does not name line and limit"
    [[ ! -e "$work/b.exr" ]] || fail "an output file was left behind"
    printf 'surface m() { FB = texture("noise"); FB = floor(FB * 4); }\n' >"$work/m.islp"
    run render --shader "$work/m.islp" --precision fp32 -o "$work/m.exr"
    [[ $status -eq 1 && ! -e "$work/m.exr" ]] || fail "a shader gl12 cannot lower exited $status or wrote output"
    grep -q 'm.islp:1:' "$err" || fail "lowering error does not name the line"
    printf 'surface d() { FB = diffuse(); }\n' >"$work/d.isl"
    printf 'distantlight w() {\n  FB = texture("ramp");\n  if (FB[0] > .5) FB = 1;\n}\n' >"$work/w.isl"
    run render --shader "$work/d.isl" --light "$work/w.isl" --precision fp32 -o "$work/l.exr"
    [[ $status -eq 1 && ! -e "$work/l.exr" ]] || fail "a light shader gl12 cannot draw exited $status or wrote output"
    grep -q 'w.isl:3:.*error: mpshade renders a light shader whose colour is one framebuffer expression' "$err" \
      || fail "light-shader error does not name the line or say what is supported" ;;
  render-light-shaders)
    # The paper's leaves light (Figure 3) lights a sphere through --light FILE@X,Y,Z: its two projections, the
    # unit-colour diffuse pass multiplied onto them and the alpha write: 4 passes.
    mkdir -p "$work/tex"
    oiiotool --pattern fill:top=0.2,0.9,0.3:bottom=0.9,0.7,0.1 16x16 3 -d float -o "$work/tex/leaves.exr" \
      || fail "oiiotool cannot make leaves"
    printf 'surface d() { FB = diffuse(); }\n' >"$work/d.isl"
    run render --shader "$work/d.isl" --light "$paper/leaves.isl@0,1,1" --texture-dir "$work/tex" --geometry sphere \
      --size 32x32 --precision fp32 -o "$work/l.exr" --stats "$work/l.json"
    [[ $status -eq 0 && -s "$work/l.exr" ]] || fail "render with a light shader exited $status"
    count=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['frame']['pass_count'])" "$work/l.json")
    [[ $count -eq 4 ]] || fail "leaves lighting ran $count passes, expected 4"
    # --dialect applies to the [light-shader] sections too: this light shader is isl+ (arithmetic on varying
    # values), so it reads only under --dialect isl+, with ref and render alike.
    printf '[test]\npurpose: dialect\n\n[scene]\ngeometry: sphere\n\n[light-shader at 0,1,1]\n' >"$work/t.shader_test"
    printf 'distantlight w() { FB = texture("ramp") * color(1, 0.5, 0.25, 1); }\n\n' >>"$work/t.shader_test"
    printf '[surface]\nsurface d() { FB = diffuse(); }\n\n[expect all]\nmax-abs: 1\n' >>"$work/t.shader_test"
    run render "$work/t.shader_test" --precision fp32 -o "$work/t.exr"
    [[ $status -eq 1 ]] || fail "an isl+ light shader read as isl exited $status"
    for command in ref render; do
      extra=(); [[ $command == render ]] && extra=(--precision fp32)
      run $command "$work/t.shader_test" --dialect isl+ "${extra[@]}" -o "$work/$command.exr"
      [[ $status -eq 0 && -s "$work/$command.exr" ]] || fail "$command --dialect isl+ exited $status"
    done
    run diff "$work/ref.exr" "$work/render.exr" --metric maxabs --json
    python3 -c "import json,sys; v=json.load(open(sys.argv[1]))['maxabs']['value']; sys.exit(0 if v <= 1e-4 else 1)" \
      "$out" || fail "render and ref differ by more than 1e-4" ;;
  render-every-paper-shader-at-every-precision)
    # Textures the figures name, as small gradient EXRs; every golden program runs on GL at every precision.
    mkdir -p "$work/tex"
    for name in noisebw.tx env celtic silk rot rock moss park.env sun; do
      oiiotool --pattern fill:topleft=0.1,0.2,0.3:topright=0.9,0.5,0.1:bottomleft=0.3,0.8,0.5:bottomright=1,1,1 \
        16x16 3 -d float -o "$work/tex/$name.exr" || fail "oiiotool cannot make $name"
    done
    for shader in marble:15:11 celtic:14:11 bump:3:3 shiprockrot:18:15 toon:7:5; do
      IFS=: read -r name float_passes rgba8_passes <<<"$shader"
      params=(); [[ $name == bump ]] && params=(--param b=rot --param tx=rock)
      for precision in rgba8 fp16 fp32; do
        run render --shader "$paper/$name.isl" "${params[@]}" --texture-dir "$work/tex" \
          --light distant:0,1,1 --light ambient:0.1,0.1,0.1 --geometry sphere --size 32x32 --precision $precision \
          -o "$work/$name.exr" --stats "$work/$name.json"
        [[ $status -eq 0 && -s "$work/$name.exr" ]] || fail "$name at $precision exited $status"
        expected=$float_passes; [[ $precision == rgba8 ]] && expected=$rgba8_passes
        count=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['frame']['pass_count'])" "$work/$name.json")
        [[ $count -eq $expected ]] || fail "$name at $precision ran $count passes, expected $expected"
      done
    done
    # bump's texture names default to "" (as printed in the figure): an error at the line, not a crash.
    run render --shader "$paper/bump.isl" --texture-dir "$work/tex" --precision fp32 -o "$work/bump_default.exr"
    [[ $status -eq 1 && ! -e "$work/bump_default.exr" ]] || fail "bump with its empty default texture exited $status"
    grep -q 'bump.isl:10: error: unknown texture ""' "$err" || fail "empty texture name not reported at its line" ;;
  render-usage-errors-exit-2)
    run render --shader "$paper/marble.isl" --precision fp32
    [[ $status -eq 2 ]] || fail "missing -o exited $status"
    run render --shader "$paper/marble.isl" -o "$work/x.exr"
    [[ $status -eq 2 ]] || fail "missing --precision exited $status"
    run render --shader "$paper/leaves.isl" --precision fp32 -o "$work/x.exr" --size 64
    [[ $status -eq 1 ]] || fail "bad --size exited $status"
    grep -q -- '--size' "$err" || fail "error does not name --size" ;;
  render-frames-report-warm-timing)
    # --frames N: one cold frame, then N timed warm frames. Times are never asserted (the machine is shared);
    # what must hold is the bookkeeping: N frames listed, min <= median <= max with the median one of the
    # measured times (nearest rank), every frame filling the same pixels as the per-pass counts add up to,
    # and the rate computed from the median.
    printf 'surface t() {\n  FB = texture("ramp");\n  FB *= diffuse();\n  FB += .25;\n}\n' >"$work/t.isl"
    for frames in 1 5; do
      args=(--frames "$frames")
      [[ $frames -eq 1 ]] && args=()  # the default is one timed frame
      run render --shader "$work/t.isl" --light distant:0,0,1 --precision fp32 --size 32x32 -o "$work/t.exr" \
        --stats "$work/t.json" "${args[@]}"
      [[ $status -eq 0 ]] || fail "render --frames $frames exited $status"
      python3 - "$work/t.json" "$frames" <<'PY' || fail "--frames $frames: stats fields missing or inconsistent"
import json, sys
s = json.load(open(sys.argv[1]))
n = int(sys.argv[2])
f = s["frame"]
assert f["timed_frames"] == n and len(s["timed"]) == n, (f["timed_frames"], len(s["timed"]))
for key in ("wall_ms", "gpu_ms"):
    spread = f[key]
    assert spread["min"] <= spread["median"] <= spread["max"], (key, spread)
    times = [frame[key] for frame in s["timed"]]
    assert spread["min"] == min(times) and spread["max"] == max(times), (key, spread, times)
    assert spread["median"] == sorted(times)[(n + 1) // 2 - 1], (key, spread, times)  # nearest rank
assert f["pixels"] > 0 and f["pixels"] == sum(p["pixels"] for p in s["passes"]), f
assert all(frame["pixels"] == f["pixels"] for frame in s["timed"]), s["timed"]
assert abs(f["mpix_filled"] - f["pixels"] / 1e6) < 1e-12
median_s = f["wall_ms"]["median"] / 1e3
assert abs(f["mpix_per_second"] - f["mpix_filled"] / median_s) <= 1e-9 * f["mpix_per_second"]
assert abs(f["frames_per_second"] - 1 / median_s) <= 1e-9 * f["frames_per_second"]
assert f["pass_count"] == len(s["passes"]) > 0, s["passes"]
cold = s["cold_frame"]
assert cold["wall_ms"] > 0 and cold["gpu_ms"] >= 0 and s["compile_ms"] > 0, (cold, s["compile_ms"])
PY
    done
    run render --shader "$work/t.isl" --precision fp32 -o "$work/u.exr" --frames 0
    [[ $status -eq 2 ]] || fail "--frames 0 exited $status"
    grep -q -- '--frames' "$err" || fail "usage error does not name --frames" ;;
  *) echo "unknown case $case_name"; exit 2 ;;
esac
echo "PASS: $case_name"
