#!/usr/bin/env bash
# mpshade conform and the test-file forms of ref and render (issue 7): verdicts, reports, exit codes,
# failure images, and the same results with worker processes as without.
# Usage: conform_test.sh PATH/TO/mpshade CASE
source "$(dirname "$0")/test_prologue.sh" "$@"

# test_file NAME SHADER-BODY EXPECT-SECTIONS: a quad test whose shader is "surface s() { BODY }".
test_file() {
  mkdir -p "$(dirname "$work/corpus/$1")"
  printf '[test]\npurpose: %s\n\n[scene]\nsize: 8x8\n\n[surface]\nsurface s() { %s }\n\n%b' "$1" "$2" "$3" \
    >"$work/corpus/$1.shader_test"
}
exact='[expect all]\nmax-abs: 0\n'

case "$case_name" in
  conform-passing-corpus-exit-0-with-json-and-junit)
    # 0.25 and 0.5 are exact at every precision (k/255 is not needed: 0.25·255 = 63.75, so rgba8 is
    # checked with stored-max-abs, which accounts for the format's rounding).
    test_file basic/quarter 'FB = 0.25;' '[expect fp16 fp32]\nmax-abs: 0\n\n[expect rgba8]\nstored-max-abs: 0\n'
    test_file basic/sum 'FB = 0.25; FB += 0.25;' '[expect fp16 fp32]\nmax-abs: 0\n\n[expect rgba8]\nmax-abs: 0.004\n'
    run conform --corpus "$work/corpus" --json "$work/r.json" --junit "$work/r.xml"
    [[ $status -eq 0 ]] || fail "exited $status"
    grep -q '^basic .* rgba8 .* 2 ' "$out" || fail "summary row for basic/rgba8 missing"
    [[ $(jq '.cases | length' "$work/r.json") -eq 6 ]] || fail "JSON does not hold 6 cases"
    [[ $(jq -r '[.cases[] | select(.test == "basic/sum" and .precision == "fp32")][0].metrics."max-abs"' "$work/r.json") == 0 ]] ||
      fail "JSON max-abs of basic/sum at fp32 is not 0"
    [[ $(jq -r '.cases[0].passes' "$work/r.json") -ge 1 ]] || fail "JSON has no pass count"
    grep -q '<testsuite name="conformance.fp16" tests="2" failures="0"' "$work/r.xml" || fail "JUnit suite for fp16" ;;
  conform-failing-bound-exit-1-with-images-and-reproduce)
    # rgba8 stores 0.3 as 77/255 = 0.30196: 0.00196 from the reference, over a bound of 0.
    test_file basic/third 'FB = 0.3;' "$exact"
    run conform --corpus "$work/corpus" --precision rgba8 --artifacts "$work/failures"
    [[ $status -eq 1 ]] || fail "exited $status"
    grep -q 'fail: basic/third at rgba8' "$err" || fail "failure not reported"
    grep -q 'max-abs 0.00196.* > 0 (bound at line' "$err" || fail "failure does not give value and bound"
    grep -q 'reproduce: mpshade ref .*third.shader_test' "$err" || fail "no reproduce command"
    for image in reference result flip_heatmap; do
      [[ -s $work/failures/basic/third.rgba8/$image.exr ]] || fail "no $image.exr written"
    done ;;
  conform-divergence-is-reported-not-failed)
    # fp16 keeps 0.3 as binary16 rounded toward zero: exact against store(ref), not against ref.
    test_file iso/over 'FB = 0.3;' '[expect fp32]\nmax-abs: 1e-7\n\n[expect fp16]\nstored-max-abs: 0\n\n[expect rgba8]\ndivergence: quantised to k/255\nmax-abs: 0.002\n'
    run conform --corpus "$work/corpus" --json "$work/r.json"
    [[ $status -eq 0 ]] || fail "exited $status"
    [[ $(jq -r '.cases[] | select(.precision == "rgba8") | .status' "$work/r.json") == expected-divergence ]] ||
      fail "rgba8 not an expected divergence" ;;
  conform-bad-inputs-exit-1-naming-file-and-option)
    mkdir -p "$work/corpus/x"
    printf '[test]\npurpose: p\n[scene]\nsize: huge\n' >"$work/corpus/x/broken.shader_test"
    run conform --corpus "$work/corpus"
    [[ $status -eq 1 ]] || fail "malformed test exited $status"
    grep -q 'broken.shader_test:4:7: error: size: expected WIDTHxHEIGHT' "$err" || fail "malformed test: no file:line:col"
    run conform --corpus "$work/corpus" --filter '('
    [[ $status -eq 1 ]] && grep -q "\-\-filter '(': not a regular expression" "$err" || fail "bad --filter"
    run conform --corpus "$work/nothing"
    [[ $status -eq 1 ]] && grep -q "not a folder" "$err" || fail "missing corpus"
    test_file x/Bad-Name 'FB = 0;' "$exact"
    run conform --corpus "$work/corpus" --filter none
    [[ $status -eq 1 ]] && grep -q "Bad-Name.shader_test: error: test file names" "$err" || fail "bad name not refused"
    run conform --corpus "$work/corpus" -j 0
    [[ $status -eq 2 ]] || fail "-j 0 exited $status" ;;
  conform-workers-give-the-same-results)
    for i in 1 2 3 4 5; do test_file many/t$i "FB = 0.$i; FB *= 0.5;" '[expect all]\nmax-abs: 0.004\n'; done
    run conform --corpus "$work/corpus" --json "$work/one.json"
    [[ $status -eq 0 ]] || fail "-j 1 exited $status"
    run conform --corpus "$work/corpus" --json "$work/two.json" -j 2
    [[ $status -eq 0 ]] || fail "-j 2 exited $status"
    strip='[.cases[] | {test, precision, status, metrics, passes, pixels_filled}]'
    diff <(jq "$strip" "$work/one.json") <(jq "$strip" "$work/two.json") >"$work/diff" || fail "results differ: $(cat "$work/diff")" ;;
  ref-and-render-take-a-test-file)
    test_file basic/half 'FB = 0.5;' "$exact"
    run ref "$work/corpus/basic/half.shader_test" -o "$work/ref.exr"
    [[ $status -eq 0 && -s $work/ref.exr ]] || fail "ref TESTFILE exited $status"
    run render "$work/corpus/basic/half.shader_test" --precision fp16 -o "$work/fp16.exr"
    [[ $status -eq 0 && -s $work/fp16.exr ]] || fail "render TESTFILE exited $status"
    run render "$work/corpus/basic/half.shader_test" --shader x.isl --precision fp16 -o "$work/x.exr"
    [[ $status -eq 2 ]] && grep -q "give TESTFILE or --shader" "$err" || fail "TESTFILE with --shader not refused"
    test_file basic/typo 'FB = colr(1, 1, 1, 1);' "$exact"
    run render "$work/corpus/basic/typo.shader_test" --precision fp16 -o "$work/y.exr"
    [[ $status -eq 1 ]] && grep -q "typo.shader_test:8:20: error: unknown function 'colr'" "$err" ||
      fail "shader error does not carry the test file's line"
    [[ ! -e $work/y.exr ]] || fail "output left behind" ;;
  sweep-writes-cost-and-loss-per-precision)
    # 0.25 and 0.5 are exact at fp16/fp32; rgba8 stores 64/255 = 0.25098 and 128/255 = 0.50196, 0.00098 and
    # 0.00196 from the reference. The report must show exactly those losses (median: the smaller, by nearest
    # rank of two), and the same figures from --from as from its own run.
    test_file basic/quarter 'FB = 0.25;' '[expect fp16 fp32]\nmax-abs: 0\n\n[expect rgba8]\nmax-abs: 0.001\n'
    test_file other/half 'FB = 0.5;' '[expect all]\nmax-abs: 0.002\n'
    run sweep --corpus "$work/corpus" -o "$work/report"
    [[ $status -eq 0 ]] || fail "sweep exited $status"
    [[ -s "$work/report/precision_sweep.md" && -s "$work/report/precision_sweep.json" ]] || fail "report files missing"
    grep -q '^| fp32 | 2 | 2 | 0 | 0 | 0 |' "$out" || fail "stdout has no fp32 totals row"
    json="$work/report/precision_sweep.json"
    [[ $(jq '.totals | length' "$json") -eq 3 && $(jq '.tests' "$json") -eq 2 ]] || fail "JSON: 3 precisions, 2 tests"
    python3 - "$json" <<'PY' || fail "rgba8 losses are not 64/255 - 0.25 and 128/255 - 0.5"
import json, sys
totals = {row["precision"]: row for row in json.load(open(sys.argv[1]))["totals"]}
assert abs(totals["rgba8"]["max_abs"]["median"] - (64 / 255 - 0.25)) < 1e-6, totals["rgba8"]["max_abs"]
assert abs(totals["rgba8"]["max_abs"]["max"] - (128 / 255 - 0.5)) < 1e-6, totals["rgba8"]["max_abs"]
assert totals["fp32"]["max_abs"]["max"] == 0 and totals["fp32"]["gpu_time_relative_to_fp32"] == 1
PY
    grep -q '^## Per category' "$work/report/precision_sweep.md" || fail "no per-category section"
    grep -q '^| other | fp16 | 1 |' "$work/report/precision_sweep.md" || fail "no row for category other at fp16"
    run conform --corpus "$work/corpus" --json "$work/r.json"
    run sweep --from "$work/r.json" -o "$work/again"
    [[ $status -eq 0 ]] || fail "sweep --from exited $status"
    [[ $(jq '.totals[0].max_abs' "$work/again/precision_sweep.json") == $(jq '.totals[0].max_abs' "$json") ]] ||
      fail "--from gives other figures than the run"
    printf 'not json' >"$work/bad.json"
    run sweep --from "$work/bad.json" -o "$work/none"
    [[ $status -eq 1 ]] || fail "bad --from exited $status"
    grep -q -- "--from '.*bad.json': not the JSON of mpshade conform --json" "$err" || fail "bad --from not named"
    [[ ! -e "$work/none/precision_sweep.md" ]] || fail "a report was written after an error"
    run sweep --corpus "$work/corpus"
    [[ $status -eq 2 ]] || fail "missing -o exited $status" ;;
  conform-a-crashing-case-is-its-own-verdict-and-the-run-goes-on)
    # A slow case (a 2000-pass chain on 256x256: seconds, where the others take milliseconds) comes first in
    # corpus order, so the one worker is running it when the test kills that worker with SIGSEGV, as a
    # segfault in the compiler or the driver would. Every other case must still run and be reported, the
    # crash must be named with its signal, JSON and JUnit written, and the exit status 1.
    mkdir -p "$work/corpus/a"
    printf '[test]\npurpose: slow\n\n[scene]\nsize: 256x256\n\n[surface]\nsurface s() { FB = 0.5; repeat (2000) FB *= 0.9999; }\n\n[expect all]\nmax-abs: 0.1\n' \
      >"$work/corpus/a/slow.shader_test"
    for i in 1 2 3; do test_file b/good$i "FB = 0.$i;" '[expect all]\nmax-abs: 0.004\n'; done
    "$mpshade" conform --corpus "$work/corpus" --precision fp32 -j1 --no-rerun --json "$work/r.json" \
      --junit "$work/r.xml" >"$out" 2>"$err" &
    parent=$!
    worker=
    for _ in $(seq 100); do
      worker=$(pgrep -P "$parent" | head -n 1)
      [[ -n $worker ]] && break
      sleep 0.05
    done
    [[ -n $worker ]] || fail "no worker process appeared"
    sleep 0.3
    kill -SEGV "$worker"
    wait "$parent"
    status=$?
    [[ $status -eq 1 ]] || fail "exited $status"
    [[ $(jq -r '.cases[] | select(.test == "a/slow") | .status' "$work/r.json") == crash ]] || fail "no crash verdict"
    jq -r '.cases[] | select(.test == "a/slow") | .message' "$work/r.json" | grep -q 'signal 11' ||
      fail "the crash does not name its signal"
    [[ $(jq '[.cases[] | select(.status == "pass")] | length' "$work/r.json") -eq 3 ]] || fail "the good cases were not all run"
    grep -q 'crash: a/slow at fp32' "$err" || fail "the crash is not reported on stderr"
    grep -q '<error message="crash">' "$work/r.xml" || fail "JUnit has no crash"
    grep -q '<testsuite name="conformance.fp32" tests="4"' "$work/r.xml" || fail "JUnit does not hold the four cases" ;;
  conform-timeout-kills-the-case-not-the-run)
    mkdir -p "$work/corpus/a"
    printf '[test]\npurpose: slow\n\n[scene]\nsize: 256x256\n\n[surface]\nsurface s() { FB = 0.5; repeat (2000) FB *= 0.9999; }\n\n[expect all]\nmax-abs: 0.1\n' \
      >"$work/corpus/a/slow.shader_test"
    test_file b/good 'FB = 0.25;' '[expect all]\nmax-abs: 0.004\n'
    run conform --corpus "$work/corpus" --precision fp16 --precision fp32 -j2 --timeout 3 --json "$work/r.json"
    [[ $status -eq 1 ]] || fail "exited $status"
    [[ $(jq -r '[.cases[] | select(.test == "a/slow") | .status] | unique | join(",")' "$work/r.json") == timeout ]] ||
      fail "the slow case is not a timeout at both precisions"
    grep -q 'per-case timeout of 3 s' "$err" || fail "the timeout is not explained"
    [[ $(jq '[.cases[] | select(.test == "b/good" and .status == "pass")] | length' "$work/r.json") -eq 2 ]] ||
      fail "the good test did not pass at both precisions" ;;
  conform-shards-partition-the-run-and-merge-to-it)
    for i in 1 2 3 4 5 6 7; do test_file s/t$i "FB = 0.$i;" '[expect all]\nmax-abs: 0.004\n'; done
    run conform --corpus "$work/corpus" --json "$work/whole.json"
    [[ $status -eq 0 ]] || fail "the whole run exited $status"
    cp "$out" "$work/whole.txt"
    for i in 1 2 3; do
      run conform --corpus "$work/corpus" --shard $i/3 --json "$work/shard$i.json"
      [[ $status -eq 0 ]] || fail "shard $i exited $status"
      [[ $(jq -r .shard "$work/shard$i.json") == "$i/3" ]] || fail "shard $i does not record its shard"
    done
    names() { jq -r '.cases[] | .test + "/" + .precision' "$@" | sort; }
    [[ $(names "$work/shard1.json" "$work/shard2.json" "$work/shard3.json" | uniq -d | wc -l) -eq 0 ]] ||
      fail "shards overlap"
    diff <(names "$work/shard1.json" "$work/shard2.json" "$work/shard3.json") <(names "$work/whole.json") >/dev/null ||
      fail "the shards together are not the whole run"
    for i in 1 2 3; do  # 7 tests dealt to 3 shards: 3, 2, 2 tests, 3 precisions each
      [[ $(jq '.cases | length' "$work/shard$i.json") -ge 6 && $(jq '.cases | length' "$work/shard$i.json") -le 9 ]] ||
        fail "shard $i is unbalanced"
    done
    run conform --merge "$work/shard3.json" "$work/shard1.json" "$work/shard2.json" --json "$work/merged.json" \
      --junit "$work/merged.xml"
    [[ $status -eq 0 ]] || fail "merge exited $status"
    diff "$out" "$work/whole.txt" >"$work/diff" || fail "the merged summary differs: $(cat "$work/diff")"
    # The three oracles' numbers travel through the workers and the merge unchanged.
    strip='[.cases[] | {test, precision, status, metrics, passes, oracles, disagreeing}]'
    diff <(jq "$strip" "$work/merged.json") <(jq "$strip" "$work/whole.json") >/dev/null || fail "merged JSON differs"
    run conform --merge "$work/shard1.json" "$work/shard1.json"
    [[ $status -eq 1 ]] && grep -q "is in both" "$err" || fail "overlapping shards were merged"
    GTEST_TOTAL_SHARDS=3 GTEST_SHARD_INDEX=1 "$mpshade" conform --corpus "$work/corpus" --json "$work/env.json" >"$out" 2>"$err"
    diff <(names "$work/env.json") <(names "$work/shard2.json") >/dev/null || fail "GTEST_SHARD_INDEX=1 is not --shard 2/3"
    run conform --corpus "$work/corpus" --shard 4/3
    [[ $status -eq 1 ]] && grep -q -- "--shard '4/3'" "$err" || fail "a bad --shard is not named" ;;
  conform-baseline-decides-what-is-unexpected)
    # rgba8 stores 0.3 as 77/255: 0.00196 off, over a bound of 0 (a real failure at rgba8 only).
    test_file basic/third 'FB = 0.3;' "$exact"
    test_file basic/half 'FB = 0.5;' '[expect all]\nmax-abs: 0.002\n'
    printf '# known\nfail gl12/rgba8 basic/th.*\n' >"$work/baseline.txt"
    run conform --corpus "$work/corpus" --precision rgba8 --precision fp32 --baseline "$work/baseline.txt" \
      --json "$work/r.json" --junit "$work/r.xml"
    [[ $status -eq 0 ]] || fail "an expected failure exited $status"
    [[ $(jq -r '.cases[] | select(.test == "basic/third" and .precision == "rgba8") | .outcome' "$work/r.json") == expected-failure ]] ||
      fail "outcome is not expected-failure"
    grep -q 'skipped message="expected-failure (baseline): fail"' "$work/r.xml" || fail "JUnit does not skip it"
    printf 'fail gl12/* basic/half\n' >"$work/baseline.txt"
    run conform --corpus "$work/corpus" --precision fp32 --baseline "$work/baseline.txt"
    [[ $status -eq 1 ]] && grep -q 'unexpected pass (the baseline expects a failure): pass: basic/half at fp32' "$err" ||
      fail "an unexpected pass is not reported as such"
    printf 'fail gl12/rgba9 x\n' >"$work/baseline.txt"
    run conform --corpus "$work/corpus" --baseline "$work/baseline.txt"
    [[ $status -eq 1 ]] && grep -q 'baseline.txt:1:11: error:' "$err" || fail "a bad baseline is not located" ;;
  compare-runs-lists-fixes-regressions-and-drift)
    test_file c/steady 'FB = 0.5;' '[expect all]\nmax-abs: 0.002\n'
    test_file c/breaks 'FB = 0.25;' '[expect all]\nmax-abs: 0.002\n'
    test_file c/gone 'FB = 0.25;' '[expect all]\nmax-abs: 0.002\n'
    run conform --corpus "$work/corpus" --precision rgba8 --json "$work/a.json"
    [[ $status -eq 0 ]] || fail "first run exited $status"
    # 0.3 at rgba8 is 0.00196 off: over 0.001, so c/breaks regresses; c/gone leaves, c/new arrives.
    test_file c/breaks 'FB = 0.3;' '[expect all]\nmax-abs: 0.001\n'
    rm "$work/corpus/c/gone.shader_test"
    test_file c/new 'FB = 0.5;' '[expect all]\nmax-abs: 0.002\n'
    run conform --corpus "$work/corpus" --precision rgba8 --json "$work/b.json" --compare "$work/a.json" \
      --compare-json "$work/cmp.json"
    [[ $status -eq 1 ]] || fail "the failing second run exited $status"
    grep -q '0 fixed, 1 regressed, 0 changed failure, 1 new, 1 removed' "$out" || fail "conform --compare table"
    [[ $(jq -r '.regressions[0].case' "$work/cmp.json") == c/breaks/rgba8 ]] || fail "comparison JSON"
    run compare-runs "$work/a.json" "$work/b.json"
    [[ $status -eq 1 ]] && grep -q '  c/breaks/rgba8 .* pass .* -> fail' "$out" || fail "compare-runs A B"
    run compare-runs "$work/b.json" "$work/a.json" --json "$work/back.json"
    [[ $status -eq 0 ]] && [[ $(jq -r '.fixes[0].case' "$work/back.json") == c/breaks/rgba8 ]] || fail "compare-runs B A"
    run compare-runs "$work/a.json" "$work/missing.json"
    [[ $status -eq 1 ]] && grep -q "missing.json': cannot read" "$err" || fail "a missing file is not named" ;;
  conform-progress-line-only-on-a-terminal)
    for i in 1 2 3; do test_file p/t$i "FB = 0.$i;" '[expect all]\nmax-abs: 0.004\n'; done
    run conform --corpus "$work/corpus"
    grep -q '\[[0-9]*/9\]' "$err" && fail "progress printed off a terminal"
    [[ ! -s $err ]] || fail "stderr is not empty off a terminal with nothing to report"
    script -qec "'$mpshade' conform --corpus '$work/corpus'" "$work/tty.log" >/dev/null
    grep -q '\[9/9\] 0 unexpected' "$work/tty.log" || fail "no progress line on a terminal"
    grep -q 'category .*prec .*pass' "$work/tty.log" || fail "no summary on a terminal" ;;
  *) echo "unknown case $case_name"; exit 2 ;;
esac
echo "PASS: $case_name"
