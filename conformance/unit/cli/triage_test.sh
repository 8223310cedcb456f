#!/usr/bin/env bash
# Pass-list files and mpshade triage (issue 15): compile -o, render --passes, triage's three buckets and its
# blame. Usage: triage_test.sh PATH/TO/mpshade CASE (run from the repository root).
source "$(dirname "$0")/test_prologue.sh" "$@"
paper=corpus/shaders/paper

# The textures the paper's figures name, as small gradient EXRs (as compile_render_test.sh makes them).
make_textures() {
  mkdir -p "$work/tex"
  for name in noisebw.tx env celtic silk rot rock moss park.env sun leaves; do
    oiiotool --pattern fill:topleft=0.1,0.2,0.3:topright=0.9,0.5,0.1:bottomleft=0.3,0.8,0.5:bottomright=1,1,1 \
      16x16 3 -d float -o "$work/tex/$name.exr" || fail "oiiotool cannot make $name"
  done
}
scene=(--geometry sphere --size 32x32 --light distant:0,1,1 --light ambient:0.1,0.1,0.1)

case "$case_name" in
  compile-o-writes-a-list-render-passes-runs-it)
    make_textures
    run compile "$paper/marble.isl" --precision fp16 -o "$work/marble.passes"
    [[ $status -eq 0 && ! -s "$out" ]] || fail "compile -o exited $status or printed the listing"
    # The file is the listing plus the table's entry lines (4 channels of 6 entries).
    grep -q '^table 0 size=6 user table tab$' "$work/marble.passes" || fail "no table line"
    [[ $(grep -c '^  red \|^  green \|^  blue \|^  alpha ' "$work/marble.passes") -eq 4 ]] || fail "no entry lines"
    run render --shader "$paper/marble.isl" "${scene[@]}" --texture-dir "$work/tex" --precision fp16 -o "$work/compiled.exr"
    [[ $status -eq 0 ]] || fail "render exited $status"
    run render --passes "$work/marble.passes" "${scene[@]}" --texture-dir "$work/tex" --precision fp16 -o "$work/given.exr"
    [[ $status -eq 0 ]] || fail "render --passes exited $status"
    # The list holds every value the executor uses at binary32 precision (%.9g), so the images are identical.
    run diff "$work/compiled.exr" "$work/given.exr" --json
    python3 -c "import json,sys; m=json.load(open(sys.argv[1])); sys.exit(0 if m['maxabs']['value'] == 0 else 1)" "$out" \
      || fail "render --passes differs from render" ;;
  compile-o-every-target-renders-as-compiled)
    make_textures
    # Four stages of one pass at rgba8: texture lookups, a constant and the previous stage.
    printf 'surface s() { FB = texture("checker"); FB *= texture("noise"); FB *= color(0.5, 0.25, 1, 1); FB += texture("ramp"); }\n' \
      >"$work/stages.isl"
    # Each target's list, read back, is the program compiled (its numbers are exact), so render --passes draws
    # render --target's image bit for bit: glsl's one shader pass (marble: a binary32 table, an environment read,
    # lighting), combiners' stages passes (shipRockRot's reads a texture variable) and a partitioned glsl (shader
    # passes saving into texture variables and reading them back).
    for config in "glsl fp32 $paper/marble.isl shader" "combiners rgba8 $paper/shiprockrot.isl stages" \
                  "combiners rgba8 $work/stages.isl stages" \
                  "glsl fp16 $paper/marble.isl copytex --limits instructions=20,textures=2"; do
      read -r target precision shader kind limits <<<"$config"
      read -ra limit_options <<<"$limits"
      label="$target $precision $shader $limits"
      run compile "$shader" --target "$target" "${limit_options[@]}" --precision "$precision" -o "$work/$target.passes"
      [[ $status -eq 0 && ! -s "$out" ]] || fail "compile -o ($label) exited $status or printed the listing"
      grep -qE "^ +[0-9]+ $kind " "$work/$target.passes" || fail "the list ($label) has no $kind pass"
      run render --shader "$shader" --target "$target" "${limit_options[@]}" "${scene[@]}" --texture-dir "$work/tex" \
        --precision "$precision" -o "$work/compiled.exr"
      [[ $status -eq 0 ]] || fail "render ($label) exited $status"
      run render --passes "$work/$target.passes" "${scene[@]}" --texture-dir "$work/tex" --precision "$precision" \
        -o "$work/given.exr"
      [[ $status -eq 0 ]] || fail "render --passes ($label) exited $status"
      run diff "$work/compiled.exr" "$work/given.exr" --json
      python3 -c "import json,sys; m=json.load(open(sys.argv[1])); sys.exit(0 if m['maxabs']['value'] == 0 else 1)" \
        "$out" || fail "render --passes ($label) differs from render"
      cmp -s "$work/compiled.exr" "$work/given.exr" || fail "the EXR files ($label) differ"
    done
    # The oracles run a glsl list too (the partitioned one, the last written): unedited, (a) and (b) hold.
    run triage --passes "$work/glsl.passes" --shader "$paper/marble.isl" "${scene[@]}" --texture-dir "$work/tex" \
      --precision fp16
    [[ $status -eq 0 ]] || fail "triage of the glsl list exited $status"
    grep -q '^(b) executor .*: holds' "$out" || fail "the executor bucket does not hold on the glsl list" ;;
  malformed-pass-list-is-an-error-at-its-line-and-column)
    run compile "$paper/toon.isl" -o "$work/toon.passes"
    [[ $status -eq 0 ]] || fail "compile -o exited $status"
    sed -i 's/blend=add(one,one)/blend=add(one,once)/' "$work/toon.passes"
    line=$(grep -n 'once' "$work/toon.passes" | head -1 | cut -d: -f1)
    column=$(( $(sed -n "${line}p" "$work/toon.passes" | grep -bo 'once' | head -1 | cut -d: -f1) + 1 ))
    run render --passes "$work/toon.passes" --shader "$paper/toon.isl" --precision fp32 -o "$work/x.exr"
    [[ $status -eq 1 && ! -e "$work/x.exr" ]] || fail "a malformed list exited $status"
    grep -q "^$work/toon.passes:$line:$column: error: expected a blend factor" "$err" \
      || fail "the error does not name $work/toon.passes:$line:$column"
    # A glsl list: an operand naming a later node is an error at it.
    run compile "$paper/marble.isl" --target glsl -o "$work/marble.passes"
    [[ $status -eq 0 ]] || fail "compile --target glsl -o exited $status"
    sed -i 's/n3 = multiply(n1, n2)/n3 = multiply(n1, n9)/' "$work/marble.passes"
    line=$(grep -n 'multiply(n1, n9)' "$work/marble.passes" | cut -d: -f1)
    column=$(( $(sed -n "${line}p" "$work/marble.passes" | grep -bo 'n9' | head -1 | cut -d: -f1) + 1 ))
    run render --passes "$work/marble.passes" --precision fp32 -o "$work/x.exr"
    [[ $status -eq 1 && ! -e "$work/x.exr" ]] || fail "a glsl list with a bad operand exited $status"
    grep -q "^$work/marble.passes:$line:$column: error: operand n9 of n3 is not an earlier node" "$err" \
      || fail "the bad operand is not named at $work/marble.passes:$line:$column"
    # A shader pass reading more texture variables than the GL has texture units: refused before any GL call.
    python3 - "$work/wide.passes" <<'PY'
import sys
variables = 100
lines = ["# mpshade passes: 1 passes, %d texture variables, 0 lookup tables, stencil bits 0x00" % variables,
         "  0 shader  nodes=%d registers=0 blend=off mask=rgba stencil=off alpha=off depth=equal  @wide.isl:1"
         % (2 * variables - 1),
         "      n0 = variable(0)"]
for k in range(1, variables):
    lines.append("      n%d = variable(%d)" % (2 * k - 1, k))
    lines.append("      n%d = add(n%d, n%d)" % (2 * k, 2 * k - 2, 2 * k - 1))
lines.append("      FB = n%d  @wide.isl:1" % (2 * variables - 2))
open(sys.argv[1], "w").write("\n".join(lines) + "\n")
PY
    run render --passes "$work/wide.passes" --precision fp32 -o "$work/x.exr"
    [[ $status -eq 1 && ! -e "$work/x.exr" ]] || fail "a shader pass over the texture units exited $status"
    grep -q "wide.isl:1: error: the shader reads 0 textures, 0 lookup tables and 100 texture variables" "$err" \
      || fail "the texture units are not the error"
    # 2000 diffuse leaves over two lights: more uniforms than one fragment program may have, refused before GL.
    python3 - "$work/lit.passes" <<'PY'
import sys
count = 2000
lines = ["# mpshade passes: 1 passes, 0 texture variables, 0 lookup tables, stencil bits 0x00",
         "  0 shader  nodes=%d registers=0 blend=off mask=rgba stencil=off alpha=off depth=equal  @lit.isl:1"
         % (2 * count - 1),
         "      n0 = diffuse"]
for k in range(1, count):
    lines.append("      n%d = diffuse" % (2 * k - 1))
    lines.append("      n%d = add(n%d, n%d)" % (2 * k, 2 * k - 2, 2 * k - 1))
lines.append("      FB = n%d  @lit.isl:1" % (2 * count - 2))
open(sys.argv[1], "w").write("\n".join(lines) + "\n")
PY
    run render --passes "$work/lit.passes" --light distant:0,1,1 --light distant:1,0,1 --precision fp32 -o "$work/x.exr"
    [[ $status -eq 1 && ! -e "$work/x.exr" ]] || fail "a shader pass over the uniform limit exited $status"
    grep -q "lit.isl:1: error: the shader's one pass needs 8000 uniform vectors" "$err" \
      || fail "the uniform limit is not the error"
    run triage --passes "$work/nonexistent.passes" --shader "$paper/toon.isl" --precision fp32
    [[ $status -eq 1 ]] || fail "a missing list exited $status"
    grep -q 'nonexistent.passes: error: cannot read' "$err" || fail "a missing list is not named" ;;
  triage-paper-shaders-hold-at-every-precision)
    make_textures
    # leaves is a light shader: it lights a diffuse surface.
    printf 'surface lit() { FB = diffuse(); }\n' >"$work/lit.isl"
    for name in marble celtic bump shiprockrot toon leaves; do
      shader=(--shader "$paper/$name.isl")
      [[ $name == bump ]] && shader+=(--param b=rot --param tx=rock)
      [[ $name == leaves ]] && shader=(--shader "$work/lit.isl" --light "$paper/leaves.isl@0,1,1")
      for precision in rgba8 fp16 fp32; do
        run triage "${shader[@]}" "${scene[@]}" --texture-dir "$work/tex" --precision $precision --json
        [[ $status -eq 0 ]] || fail "triage of $name at $precision exited $status"
        python3 - "$out" <<'PY' || fail "triage of $name at $precision: (a) or (b) over its bound"
import json, sys
report = json.load(open(sys.argv[1]))
sys.exit(0 if report["compiler"]["holds"] and report["executor"]["holds"] else 1)
PY
      done
    done ;;
  triage-edited-blend-blames-the-compiler-and-its-line)
    make_textures
    run compile "$paper/marble.isl" -o "$work/marble.passes"
    [[ $status -eq 0 ]] || fail "compile -o exited $status"
    # Pass 12 is FB *= a (line 23): dst·src. Making its destination factor one draws FB·a + FB instead.
    grep -q '^ 12 geom .*blend=add(dst_colour,zero).*marble.isl:23$' "$work/marble.passes" || fail "pass 12 moved"
    sed -i '/^ 12 geom/s/blend=add(dst_colour,zero)/blend=add(dst_colour,one)/' "$work/marble.passes"
    run triage --passes "$work/marble.passes" --shader "$paper/marble.isl" "${scene[@]}" --texture-dir "$work/tex" \
      --precision fp32 --artifacts "$work/out"
    [[ $status -eq 1 ]] || fail "triage of the edited list exited $status"
    grep -q '^(a) compiler .*: OVER' "$out" || fail "the compiler bucket is not blamed"
    grep -q '^(b) executor .*: holds' "$out" || fail "the executor bucket is blamed too (GL runs the same list)"
    grep -q 'first statement whose FB differs: corpus/shaders/paper/marble.isl:23,' "$out" \
      || fail "the edited pass's source line (23) is not named"
    [[ -s "$work/out/reference.exr" && -s "$work/out/simulator_exact.exr" && -s "$work/out/gl.exr" ]] \
      || fail "no images in --artifacts"
    # Unedited, the same list holds.
    run compile "$paper/marble.isl" -o "$work/clean.passes"
    run triage --passes "$work/clean.passes" --shader "$paper/marble.isl" "${scene[@]}" --texture-dir "$work/tex" \
      --precision fp32
    [[ $status -eq 0 ]] || fail "triage of the unedited list exited $status" ;;
  conform-reports-the-three-oracles-of-every-case)
    run conform --corpus corpus/smoke --json "$work/r.json" --junit "$work/r.xml"
    [[ $status -eq 0 ]] || fail "conform of the smoke tests exited $status"
    # Every case: (a) and (b) with error, bound and holds, (c) with max abs; none disagreeing.
    [[ $(jq '[.cases[] | select(.oracles.compiler.holds == true and .oracles.executor.holds == true
              and (.oracles.compiler.error | type) == "number" and (.oracles.executor.bound | type) == "number"
              and (.oracles.precision.max_abs | type) == "number" and (.disagreeing | length) == 0)] | length'           "$work/r.json") -eq $(jq '.cases | length' "$work/r.json") ]] || fail "a case lacks its three numbers"
    grep -q '(a)/bound (b)/bound' "$out" || grep -q '(a)/bound (b)/bound' "$err" || fail "the summary has no oracle columns"
    grep -q '<property name="compiler_error"' "$work/r.xml" || fail "JUnit carries no compiler error"
    grep -q '<property name="executor_error"' "$work/r.xml" || fail "JUnit carries no executor error" ;;
  triage-usage-errors-exit-2)
    run triage --shader "$paper/toon.isl"
    [[ $status -eq 2 ]] || fail "missing --precision exited $status"
    run triage --precision fp32
    [[ $status -eq 2 ]] || fail "no shader exited $status"
    grep -q 'no --shader (or TESTFILE) given' "$err" || fail "no shader is not explained"
    grep -q "mpshade triage --help" "$err" || fail "no hint line"
    run triage corpus/smoke/diffuse_sphere.shader_test --geometry torus --precision fp32
    [[ $status -eq 2 ]] || fail "TESTFILE with scene options exited $status" ;;
  *) echo "unknown case $case_name"; exit 2 ;;
esac
echo "PASS: $case_name"
