#!/usr/bin/env bash
# mpshade ref from the command line: images checked with oiiotool's statistics (openimageio-tools), exit
# statuses, error messages naming the option or file, and no output file after a failure.
# Usage: ref_test.sh PATH/TO/mpshade CASE (run from the repository root)
source "$(dirname "$0")/test_prologue.sh" "$@"
# stat KIND FILE: the "Stats KIND:" line of oiiotool's statistics, the four channel values.
stat() { oiiotool "$2" --printstats 2>/dev/null | sed -n "s/^ *Stats $1: \([-0-9. ]*\).*/\1/p" | xargs; }
shader() { printf '%s\n' "$2" >"$work/$1"; }
# expect_user_error PATTERN ARGS...: exit 1, the message matches, and no out.exr was left behind.
expect_user_error() {
  local pattern=$1
  shift
  run ref "$@" -o "$work/out.exr"
  [[ $status -eq 1 ]] || fail "ref $* exited $status, expected 1"
  grep -q -- "$pattern" "$err" || fail "ref $*: message does not match '$pattern'"
  [[ ! -e $work/out.exr ]] || fail "ref $*: out.exr left behind"
  [[ -z $(ls "$work" | grep -v -e stdout -e stderr -e '\.isl$' -e textures) ]] || fail "ref $*: stray files: $(ls "$work")"
}

case "$case_name" in
  ref-constant-shader-is-exact)
    # 0.25, 0.5, 0.75 are exact in binary32: min = max = the constant in every channel.
    shader c.isl 'surface c() { FB = color(0.25, 0.5, 0.75, 1); }'
    run ref --shader "$work/c.isl" --size 16x8 -o "$work/c.exr"
    [[ $status -eq 0 ]] || fail "exited $status"
    [[ $(stat Min "$work/c.exr") == "0.250000 0.500000 0.750000 1.000000" ]] || fail "min $(stat Min "$work/c.exr")"
    [[ $(stat Max "$work/c.exr") == "0.250000 0.500000 0.750000 1.000000" ]] || fail "max $(stat Max "$work/c.exr")"
    oiiotool --info "$work/c.exr" | grep -q "16 x    8, 4 channel, float openexr" || fail "not a 16x8 RGBA float EXR"
    grep -q "0 NaN pixels, 0 infinite pixels" "$out" || fail "no NaN/Inf census on stdout" ;;
  ref-ramp-on-quad-gives-pixel-centres)
    # Column x sees s = (x + 0.5)/8: R runs from 0.5/8 = 0.0625 to 7.5/8 = 0.9375, mean 0.5.
    shader r.isl 'surface r() { FB = texture("ramp"); }'
    for mode in "" --ray-cast; do
      run ref --shader "$work/r.isl" --size 8x2 $mode -o "$work/r.exr"
      [[ $status -eq 0 ]] || fail "exited $status ($mode)"
      [[ $(stat Min "$work/r.exr") == "0.062500 0.062500 0.062500 1.000000" ]] || fail "min $(stat Min "$work/r.exr") ($mode)"
      [[ $(stat Max "$work/r.exr") == "0.937500 0.937500 0.937500 1.000000" ]] || fail "max $(stat Max "$work/r.exr") ($mode)"
      [[ $(stat Avg "$work/r.exr") == "0.500000 0.500000 0.500000 1.000000" ]] || fail "avg $(stat Avg "$work/r.exr") ($mode)"
    done ;;
  ref-param-and-light-reach-the-shader)
    # shadertest: FB = diffuse() · c·f. One distant light from +z on the quad (normal +z): diffuse = 1;
    # c = (1, 0, 0, 1), f = 0.5 from --param: FB = (0.5, 0, 0, 0.5).
    run ref --shader corpus/shaders/spec/shadertest.isl --light distant:0,0,1 --param f=0.5 --size 4x4 -o "$work/s.exr"
    [[ $status -eq 0 ]] || fail "exited $status"
    [[ $(stat Min "$work/s.exr") == "0.500000 0.000000 0.000000 0.500000" ]] || fail "min $(stat Min "$work/s.exr")"
    [[ $(stat Max "$work/s.exr") == "0.500000 0.000000 0.000000 0.500000" ]] || fail "max $(stat Max "$work/s.exr")" ;;
  ref-light-shader-sets-colour-and-direction)
    # The light shader turns lightVector to (0, 0.6, 0.8) and leaves FB = 1: on the quad (N = +z)
    # diffuse() = 1 · max(0, N·L) = 0.8 everywhere, alpha 1.
    shader l.isl 'distantlight l() { lightVector = color(0, 0.6, 0.8, 0); FB = 1; }'
    shader s.isl 'surface s() { FB = diffuse(); }'
    run ref --shader "$work/s.isl" --light "$work/l.isl" --size 4x4 -o "$work/s.exr"
    [[ $status -eq 0 ]] || fail "exited $status"
    [[ $(stat Min "$work/s.exr") == "0.800000 0.800000 0.800000 1.000000" ]] || fail "min $(stat Min "$work/s.exr")"
    [[ $(stat Max "$work/s.exr") == "0.800000 0.800000 0.800000 1.000000" ]] || fail "max $(stat Max "$work/s.exr")" ;;
  ref-png-is-written-beside-the-exr)
    shader c.isl 'surface c() { FB = color(0.25, 0.5, 0.75, 1); }'
    run ref --shader "$work/c.isl" --geometry sphere --size 16x16 -o "$work/c.exr" --png "$work/c.png"
    [[ $status -eq 0 ]] || fail "exited $status"
    oiiotool --info "$work/c.png" | grep -q "png" || fail "no PNG written"
    # The sphere covers only the middle: the corners hold the background (0, 0, 0, 0).
    [[ $(stat Min "$work/c.exr") == "0.000000 0.000000 0.000000 0.000000" ]] || fail "min $(stat Min "$work/c.exr")" ;;
  ref-bad-inputs-exit-1-and-leave-nothing)
    shader c.isl 'surface c(parameter float k = 1) { FB = k; }'
    shader t.isl 'surface t() { FB = texture("unknown_name"); }'
    shader f.isl 'surface f() { FB = texture("broken"); }'
    shader e.isl 'surface e() { FB = nosuch; }'
    shader l.isl 'distantlight l() { FB = color(1, 1, 1, 1); }'
    mkdir -p "$work/textures" && echo "not a png" >"$work/textures/broken.png"
    expect_user_error "--geometry" --shader "$work/c.isl" --geometry teapot
    expect_user_error "--size '64'" --shader "$work/c.isl" --size 64
    expect_user_error "--param 'k'" --shader "$work/c.isl" --param k
    expect_user_error "--param 'q=1'" --shader "$work/c.isl" --param q=1
    expect_user_error "--param 'k=a,b'" --shader "$work/c.isl" --param k=a,b
    expect_user_error 'unknown texture "unknown_name"' --shader "$work/t.isl"
    expect_user_error "broken.png" --shader "$work/f.isl" --texture-dir "$work/textures"
    expect_user_error "$work/l.isl.*distantlight.*--light FILE" --shader "$work/l.isl"
    expect_user_error "$work/missing.isl" --shader "$work/missing.isl"
    expect_user_error "e.isl:1:" --shader "$work/e.isl"
    expect_user_error "--light 'ambient:x'" --shader "$work/c.isl" --light ambient:x
    expect_user_error "$work/c.isl.*not a light shader" --shader "$work/c.isl" --light "$work/c.isl" ;;
  ref-usage-errors-exit-2)
    shader c.isl 'surface c() { FB = 1; }'
    run ref -o "$work/out.exr"
    [[ $status -eq 2 ]] || fail "no --shader exited $status"
    grep -q "no --shader" "$err" && grep -q "^hint: " "$err" || fail "no --shader: message or hint"
    run ref --shader "$work/c.isl"
    [[ $status -eq 2 ]] || fail "no -o exited $status"
    run ref --shader "$work/c.isl" -o "$work/out.png"
    [[ $status -eq 2 ]] || fail "-o out.png exited $status"
    grep -q "NAME.exr" "$err" || fail "-o out.png: message"
    [[ ! -e $work/out.exr && ! -e $work/out.png ]] || fail "output left behind" ;;
  *) echo "unknown case $case_name"; exit 2 ;;
esac
