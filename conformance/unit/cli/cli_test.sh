#!/usr/bin/env bash
# Command-line behaviour of mpshade that users and scripts rely on: help, version, exit codes, hints.
# Usage: cli_test.sh PATH/TO/mpshade CASE
source "$(dirname "$0")/test_prologue.sh" "$@"

case "$case_name" in
  help-lists-subcommands)
    run --help
    [[ $status -eq 0 ]] || fail "mpshade --help exited $status"
    for sub in check compile render ref diff conform sweep perf info; do
      grep -qE "^  $sub( |$)" "$out" || fail "--help does not list '$sub'"
    done ;;
  version-names-commit)
    run --version
    [[ $status -eq 0 ]] || fail "mpshade --version exited $status"
    grep -qE '^mpshade [0-9]+\.[0-9]+\.[0-9]+ \(commit [0-9a-f]{7,}(-dirty)?|unknown\)' "$out" \
      || grep -qE '^mpshade [0-9]+\.[0-9]+\.[0-9]+ \(commit (unknown|[0-9a-f]+(-dirty)?)\)$' "$out" \
      || fail "version line has no version and commit" ;;
  subcommand-help)
    for sub in check compile render ref diff conform sweep perf info; do
      run "$sub" --help
      [[ $status -eq 0 ]] || fail "mpshade $sub --help exited $status"
      grep -q "Usage" "$out" || fail "mpshade $sub --help printed no usage"
    done ;;
  unknown-option-is-usage-error)
    run --no-such-option
    [[ $status -eq 2 ]] || fail "unknown top-level option exited $status, expected 2"
    grep -q "no-such-option" "$err" || fail "error does not name the option"
    [[ $(grep -c '^hint: ' "$err") -eq 1 ]] || fail "expected exactly one hint line"
    run info --frobnicate
    [[ $status -eq 2 ]] || fail "unknown subcommand option exited $status, expected 2"
    grep -q "mpshade info --help" "$err" || fail "hint does not point at the subcommand's help" ;;
  unknown-subcommand-is-usage-error)
    run frobnicate
    [[ $status -eq 2 ]] || fail "unknown subcommand exited $status, expected 2"
    grep -q "frobnicate" "$err" || fail "error does not name the subcommand" ;;
  no-subcommand-is-usage-error)
    run
    [[ $status -eq 2 ]] || fail "no subcommand exited $status, expected 2" ;;
  info-reports-gl-and-precisions)
    run info
    [[ $status -eq 0 ]] || fail "mpshade info exited $status"
    grep -q "GL_VERSION   4.5" "$out" || fail "info does not report GL 4.5"
    grep -qE "^70000 .* 65504 " "$out" || fail "info does not show the fp16 overflow behaviour" ;;
  check-valid-shaders-exit-0)
    run check corpus/shaders/paper/marble.isl corpus/shaders/paper/toon.isl corpus/shaders/spec/shadertest.isl
    [[ $status -eq 0 ]] || fail "valid shaders exited $status"
    [[ ! -s "$err" ]] || fail "valid shaders printed diagnostics" ;;
  check-three-errors-all-reported)
    run check conformance/unit/lang/diagnostics/three_errors.isl
    [[ $status -eq 1 ]] || fail "a file with errors exited $status, expected 1"
    [[ $(grep -c ': error: ' "$err") -eq 3 ]] || fail "expected exactly three errors"
    grep -q 'three_errors.isl:4:8: error: ' "$err" || fail "first error not at 4:8"
    grep -q 'three_errors.isl:5:9: error: ' "$err" || fail "second error not at 5:9"
    grep -q 'three_errors.isl:6:21: error: ' "$err" || fail "third error not at 6:21"
    grep -q '^        \^~~~~~~$' "$err" || fail "no caret under 'texture'" ;;
  check-usage-errors-exit-2)
    run check --dialect klingon corpus/shaders/spec/shadertest.isl
    [[ $status -eq 2 ]] || fail "bad --dialect exited $status, expected 2"
    run check
    [[ $status -eq 2 ]] || fail "no file exited $status, expected 2"
    grep -q '^hint: ' "$err" || fail "no hint line" ;;
  check-missing-file-exit-1)
    run check /nonexistent/shader.isl
    [[ $status -eq 1 ]] || fail "missing file exited $status, expected 1"
    grep -q "^mpshade check: error: cannot read '/nonexistent/shader.isl'" "$err" || fail "missing file not named" ;;
  check-dump-ast-shows-data-classes)
    run check --dump-ast corpus/shaders/spec/shadertest.isl
    [[ $status -eq 0 ]] || fail "--dump-ast exited $status"
    grep -q "FunctionDef 2:1 surface 'shadertest'" "$out" || fail "no shader node"
    grep -q "Convert .* clamp\[0,1\] : varying color" "$out" || fail "no clamping conversion to varying" ;;
  check-dialect-by-extension-and-option)
    tmp=$(mktemp -d)
    printf 'surface s() { FB = sqrt(texture("t")); }\n' > "$tmp/plus.isl"
    cp "$tmp/plus.isl" "$tmp/plus.islp"
    run check "$tmp/plus.isl"
    [[ $status -eq 1 ]] || fail "isl+ code in a .isl file exited $status, expected 1"
    grep -q "isl+ extension" "$err" || fail "error does not name isl+"
    run check "$tmp/plus.islp"
    [[ $status -eq 0 ]] || fail ".islp file exited $status"
    run check --dialect isl+ "$tmp/plus.isl"
    [[ $status -eq 0 ]] || fail "--dialect isl+ exited $status"
    run check --dialect isl "$tmp/plus.islp"
    [[ $status -eq 1 ]] || fail "--dialect isl on .islp exited $status"
    rm -rf "$tmp" ;;
  check-include-directory)
    tmp=$(mktemp -d)
    mkdir "$tmp/inc"
    printf 'uniform float gain = 2;\n' > "$tmp/inc/gain.h"
    printf '#include "gain.h"\nsurface s() { FB = gain; }\n' > "$tmp/s.isl"
    run check "$tmp/s.isl"
    [[ $status -eq 1 ]] || fail "missing include exited $status"
    run check -I "$tmp/inc" "$tmp/s.isl"
    [[ $status -eq 0 ]] || fail "-I did not find the header (exit $status)"
    rm -rf "$tmp" ;;
  check-dump-folded-and-builtins)
    run check --dump-folded corpus/shaders/paper/marble.isl
    [[ $status -eq 0 ]] || fail "--dump-folded exited $status"
    grep -q '^folded 10:24 Binary = 0.5$' "$out" || fail "x = 1/2 not folded to 0.5"
    run check --list-builtins
    [[ $status -eq 0 ]] || fail "--list-builtins exited $status"
    grep -q 'varying color texture(uniform string texturename; parameter matrix xform; uniform float texgen)' "$out" \
      || fail "texture's full signature not listed" ;;
  check-warnings-exit-0)
    run check conformance/unit/lang/diagnostics/warnings.isl
    [[ $status -eq 0 ]] || fail "warnings only exited $status, expected 0"
    grep -q ': warning: ' "$err" || fail "no warning printed" ;;
  *) echo "unknown case $case_name"; exit 1 ;;
esac
echo "ok"
