#!/usr/bin/env bash
# Command-line behaviour of mpshade that users and scripts rely on: help, version, exit codes, hints.
# Usage: cli_test.sh PATH/TO/mpshade CASE
set -uo pipefail
mpshade=$1
case_name=$2
out=$(mktemp) err=$(mktemp)
trap 'rm -f "$out" "$err"' EXIT

fail() { echo "FAIL: $*"; echo "--- stdout"; cat "$out"; echo "--- stderr"; cat "$err"; exit 1; }
run() { "$mpshade" "$@" >"$out" 2>"$err"; status=$?; }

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
  *) echo "unknown case $case_name"; exit 1 ;;
esac
echo "ok"
