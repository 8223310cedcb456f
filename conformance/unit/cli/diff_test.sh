#!/usr/bin/env bash
# mpshade diff from the command line: metrics on images made here with oiiotool (openimageio-tools, which
# ci/setup installs), exit statuses, error messages, --json, --fail-above and --heatmap.
# Usage: diff_test.sh PATH/TO/mpshade CASE
source "$(dirname "$0")/test_prologue.sh" "$@"
# json_field OBJECT KEY: a scalar of one metric's object in the one-line JSON on stdout.
json_field() { sed -E "s/.*\"$1\":\{([^{}]|\[[^]]*\])*\"$2\":([^,}]*).*/\2/" "$out"; }
# near VALUE EXPECTED TOLERANCE
near() { awk -v v="$1" -v e="$2" -v t="$3" 'BEGIN { d = v - e; if (d < 0) d = -d; exit !(d <= t) }'; }
constant() { oiiotool --pattern "constant:color=$1" "$2" 3 -d "$3" -o "$work/$4" || fail "oiiotool could not make $4"; }

case "$case_name" in
  diff-identical-images-give-zero)
    oiiotool --pattern noise:type=uniform:min=0:max=2 32x24 3 -d float -o "$work/noise.exr" || fail "oiiotool"
    run diff "$work/noise.exr" "$work/noise.exr" --json
    [[ $status -eq 0 ]] || fail "identical images exited $status"
    for metric in flip hdrflip; do
      for key in mean max weighted_median q1 q3; do
        [[ $(json_field $metric $key) == 0.0 ]] || fail "$metric $key is $(json_field $metric $key), not 0"
      done
    done
    [[ $(json_field maxabs value) == 0.0 ]] || fail "maxabs is not 0"
    [[ $(json_field rmse value) == 0.0 ]] || fail "rmse is not 0"
    [[ $(json_field ulp max) == 0.0 ]] || fail "ulp is not 0"
    [[ $(json_field psnr identical) == true && $(json_field psnr value) == null ]] || fail "psnr of identical images"
    [[ $(json_field nan failed) == false ]] || fail "census failed on identical images" ;;
  diff-constant-greys-hand-derived)
    # flip_test.cpp derives 0.451850 by hand for linear grey 0.5 against 0.25.
    constant 0.5,0.5,0.5 24x16 float ref.exr
    constant 0.25,0.25,0.25 24x16 float test.exr
    run diff "$work/ref.exr" "$work/test.exr" --metric flip --json
    [[ $status -eq 0 ]] || fail "exited $status"
    near "$(json_field flip mean)" 0.451850 1e-4 || fail "flip mean $(json_field flip mean), expected 0.451850"
    near "$(json_field flip weighted_median)" 0.451850 1e-4 || fail "weighted median"
    run diff "$work/ref.exr" "$work/test.exr" --metric rmse --json
    near "$(json_field rmse value)" 0.2165063509 1e-9 || fail "rmse $(json_field rmse value), expected 0.25·√(3/4)" ;;
  diff-reads-tiff-through-the-module-and-mpshade-does-not-link-openimageio)
    # Linking OpenImageIO costs every process start about 0.5 s (core/image/image_decoding.h): mpshade must not
    # need it, and must still read what only OpenImageIO reads (TIFF here) through its module.
    readelf -d "$mpshade" >"$work/dynamic" || fail "readelf failed"
    ! grep -q 'libOpenImageIO' "$work/dynamic" || fail "mpshade links OpenImageIO: $(grep OpenImageIO "$work/dynamic")"
    constant 0.375,0.5,0.625 8x8 float ref.tif
    constant 0.375,0.5,0.625 8x8 float ref.exr
    constant 0.5,0.5,0.625 8x8 float test.exr
    run diff "$work/ref.tif" "$work/ref.exr" --json
    [[ $status -eq 0 ]] || fail "a float TIFF against the same EXR exited $status"
    [[ $(json_field maxabs value) == 0.0 ]] || fail "float TIFF and EXR of the same constant differ"
    run diff "$work/ref.tif" "$work/test.exr" --metric maxabs --json
    near "$(json_field maxabs value)" 0.125 1e-9 || fail "max abs $(json_field maxabs value), expected 0.5 - 0.375"
    printf 'II*\0garbage' >"$work/broken.tif"
    run diff "$work/broken.tif" "$work/ref.exr"
    [[ $status -eq 1 ]] || fail "a broken TIFF exited $status, expected 1"
    grep -q "broken.tif" "$err" || fail "the error does not name the broken TIFF" ;;
  diff-png-is-srgb-decoded)
    # oiiotool stores 0.5 in a PNG as code 128, which decodes to linear ((128/255 + 0.055)/1.055)^2.4 = 0.2158605.
    constant 0.5,0.5,0.5 16x16 uint8 ref.png
    constant 0.2158605,0.2158605,0.2158605 16x16 float test.exr
    run diff "$work/ref.png" "$work/test.exr" --json
    [[ $status -eq 0 ]] || fail "exited $status"
    near "$(json_field maxabs value)" 0 1e-6 || fail "maxabs $(json_field maxabs value): PNG not decoded to linear"
    near "$(json_field flip mean)" 0 1e-3 || fail "flip mean $(json_field flip mean)" ;;
  diff-fail-above-gates-on-the-mean)
    constant 0.5,0.5,0.5 16x16 float ref.exr
    constant 0.25,0.25,0.25 16x16 float test.exr
    run diff "$work/ref.exr" "$work/test.exr" --metric flip --fail-above 0.5
    [[ $status -eq 0 ]] || fail "mean 0.45 with --fail-above 0.5 exited $status"
    run diff "$work/ref.exr" "$work/test.exr" --metric flip --fail-above 0.4
    [[ $status -eq 1 ]] || fail "mean 0.45 with --fail-above 0.4 exited $status"
    grep -q "exceeds --fail-above 0.4" "$err" || fail "no message about --fail-above"
    run diff "$work/ref.exr" "$work/test.exr" --fail-above 0.4
    [[ $status -eq 1 ]] || fail "--metric all does not gate on flip" ;;
  diff-nan-in-test-always-fails)
    # TEST = (√−1, √0.0625, √0.0625) = (NaN, 0.25, 0.25) against REF (0.5, 0.25, 0.25).
    constant 0.5,0.25,0.25 4x4 float ref.exr
    oiiotool --pattern constant:color=-1,0.0625,0.0625 4x4 3 --powc 0.5 -d float -o "$work/nan.exr" || fail "oiiotool"
    run diff "$work/ref.exr" "$work/nan.exr" --metric rmse --json
    [[ $status -eq 1 ]] || fail "NaN in TEST exited $status"
    [[ $(json_field nan failures) == 16 && $(json_field nan test_nan) == 16 ]] || fail "census counts"
    [[ $(json_field rmse value) == 0.0 ]] || fail "rmse should compare the finite G and B values only"
    grep -q "16 pixel(s) with NaN or Inf where REF is finite" "$err" || fail "no census message"
    # NaN in REF only is reported, not a failure.
    run diff "$work/nan.exr" "$work/ref.exr" --metric nan --json
    [[ $status -eq 0 ]] || fail "NaN in REF only exited $status"
    [[ $(json_field nan reference_only) == 16 ]] || fail "reference_only count"
    # The census map: every pixel fails, so every pixel is red.
    run diff "$work/ref.exr" "$work/nan.exr" --metric nan --heatmap "$work/census.png"
    oiiotool "$work/census.png" --printstats | grep -q "Constant Color: 255.00 0.00 0.00 255.00 (of 255)" \
      || fail "the census map of an all-NaN TEST is not all red" ;;
  diff-bad-inputs-exit-1)
    constant 0.5,0.5,0.5 16x16 float a.exr
    constant 0.5,0.5,0.5 8x8 float small.exr
    oiiotool --pattern constant:color=1,2,3,4,5 16x16 5 -d float -o "$work/five.exr" || fail "oiiotool"
    constant 0.5,0.5,0.5 16x16 uint8 a.png
    run diff "$work/a.exr" "$work/small.exr"
    [[ $status -eq 1 ]] || fail "different sizes exited $status"
    grep -q "a.exr' is 16x16 but TEST '.*small.exr' is 8x8" "$err" || fail "size error does not name both files"
    run diff "$work/a.exr" "$work/missing.exr"
    [[ $status -eq 1 ]] && grep -q "missing.exr" "$err" || fail "missing file: status $status"
    run diff "$work/five.exr" "$work/a.exr"
    [[ $status -eq 1 ]] && grep -q "five.exr' has 5 channels" "$err" || fail "five channels: status $status"
    run diff "$work/a.exr" "$work/a.png" --metric ulp
    [[ $status -eq 1 ]] && grep -q "a.png' stores integers" "$err" || fail "ulp of a PNG: status $status"
    for file in "$out" "$err"; do [[ $(grep -c "error:" "$file") -le 1 ]] || fail "more than one error line"; done
    OCIO=$work/missing.ocio run diff "$work/a.exr" "$work/a.exr" --metric flip
    [[ $status -eq 1 ]] && grep -q "OpenColorIO display transform from \$OCIO=.*missing.ocio" "$err" \
      || fail "a bad \$OCIO: status $status" ;;
  diff-bad-options-are-usage-errors)
    constant 0.5,0.5,0.5 8x8 float a.exr
    for options in "--metric frobnicate" "--ppd -1" "--ppd abc" "--metric psnr --fail-above 20" \
                   "--metric rmse --heatmap $work/h.png" "--fail-above x"; do
      # shellcheck disable=SC2086
      run diff "$work/a.exr" "$work/a.exr" $options
      [[ $status -eq 2 ]] || fail "'$options' exited $status, expected 2"
      [[ $(grep -c '^hint: ' "$err") -eq 1 ]] || fail "'$options': expected one hint line"
    done
    run diff "$work/a.exr"
    [[ $status -eq 2 ]] || fail "a missing TEST exited $status" ;;
  diff-heatmap-is-a-magma-png)
    constant 0.5,0.5,0.5 8x8 float a.exr
    run diff "$work/a.exr" "$work/a.exr" --heatmap "$work/heat.png"
    [[ $status -eq 0 ]] || fail "exited $status"
    oiiotool --info "$work/heat.png" | grep -q "8 x    8, 4 channel, uint8 png" || fail "heatmap is not an 8x8 RGBA PNG"
    # Error 0 is magma's first colour #000004.
    oiiotool "$work/heat.png" --printstats | grep -q "Constant Color: 0.00 0.00 4.00 255.00 (of 255)" \
      || fail "the heatmap of identical images is not magma(0)"
    [[ -z $(find "$work" -name '.heat*') ]] || fail "a temporary file was left behind" ;;
  diff-swapping-changes-only-hdr-exposures)
    oiiotool --pattern noise:type=uniform:min=0:max=4 24x24 3 -d float -o "$work/a.exr" || fail "oiiotool"
    oiiotool --pattern noise:type=uniform:min=0:max=1 24x24 3:seed=5 -d float -o "$work/b.exr" || fail "oiiotool"
    run diff "$work/a.exr" "$work/b.exr" --json
    flip_ab=$(json_field flip mean) start_ab=$(json_field hdrflip start_exposure)
    run diff "$work/b.exr" "$work/a.exr" --json
    [[ $(json_field flip mean) == "$flip_ab" ]] || fail "LDR-FLIP changed when swapped: $flip_ab vs $(json_field flip mean)"
    [[ $(json_field hdrflip start_exposure) != "$start_ab" ]] || fail "HDR exposures did not follow REF" ;;
  *) echo "unknown case $case_name"; exit 1 ;;
esac
echo "ok"
