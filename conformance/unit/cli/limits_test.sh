#!/usr/bin/env bash
# --limits (target glsl's resource budgets, issue 19) on the command line: usage errors, a partition the
# output says, a node over a limit as an input error at its line, and every --target command taking it.
# Usage: limits_test.sh PATH/TO/mpshade CASE
source "$(dirname "$0")/test_prologue.sh" "$@"

case "$case_name" in
  limits-usage-errors-exit-2)
    for bad in foo=3 textures=0 instructions=x "textures=2,textures=3"; do
      run compile corpus/shaders/paper/marble.isl --target glsl --limits "$bad"
      [[ $status -eq 2 ]] || fail "--limits $bad exited $status, expected 2"
      grep -q -- "--limits" "$err" || fail "the error does not name --limits ($bad)"
      [[ $(grep -c '^hint: ' "$err") -eq 1 ]] || fail "expected one hint line ($bad)"
    done
    run compile corpus/shaders/paper/marble.isl --limits instructions=20
    [[ $status -eq 2 ]] || fail "--limits with gl12 exited $status, expected 2"
    grep -q "takes no resource limits" "$err" || fail "the gl12 error does not say why"
    run sweep --targets gl12,glsl --target glsl --limits textures=2 -o "$work/sweep"
    [[ $status -eq 2 ]] || fail "sweep --limits with --targets exited $status, expected 2"
    for sub in compile render conform sweep triage; do
      run "$sub" --help
      grep -q -- "--limits" "$out" || fail "mpshade $sub --help does not list --limits"
    done ;;
  limits-partition-is-explained)
    # marble: 53 instructions and 3 texture units as one program (core/select/README.md, "glsl limits").
    run compile corpus/shaders/paper/marble.isl --target glsl --limits instructions=20,textures=2 --explain
    [[ $status -eq 0 ]] || fail "a partitioned compile exited $status"
    grep -q "instructions=53 over the limit instructions=20; partitioned into" "$out" || fail "no partition said"
    grep -qE "^  pass [0-9]+: save FB into texture variable" "$out" || fail "no save listed"
    run compile corpus/shaders/paper/marble.isl --target glsl
    [[ $status -eq 0 ]] || fail "unlimited glsl exited $status"
    grep -q "^# mpshade passes: 1 passes" "$out" || fail "unlimited glsl is not one pass" ;;
  limits-node-over-a-limit-is-an-input-error)
    # The environment read costs 10 instructions (the diffuse term over one light 9): instructions=9 cannot
    # hold it.
    run compile corpus/shaders/paper/marble.isl --target glsl --limits instructions=9
    [[ $status -eq 1 ]] || fail "a node over the limit exited $status, expected 1"
    grep -qE "marble.isl:[0-9]+:[0-9]+: error: target glsl: the environment read needs instructions=10 over the limit instructions=9" "$err" \
      || fail "the error does not name the line and the limit" ;;
  *) fail "unknown case $case_name" ;;
esac
