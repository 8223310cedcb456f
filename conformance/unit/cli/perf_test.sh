#!/usr/bin/env bash
# mpshade perf (issue 13): the pass-count gate, recording runs, the regression check on recorded runs and on
# two files, the dashboard (and, nightly, the dashboard drawn in headless Chromium), usage errors.
# Usage: perf_test.sh PATH/TO/mpshade CASE   (run from the repository root)
source "$(dirname "$0")/test_prologue.sh" "$@"
db=$work/history.sqlite

# gbjson FILE REPETITIONS TIME-FACTOR: Google Benchmark JSON as 1.7 writes it with --benchmark_repetitions
# (iterations, then the aggregates), for two benchmarks: fill_rate/constant/fp16/256 (2.0 ms a frame of 256²
# pixels, MPix_per_s from it) and frame/celtic/fp32/512 (17 ms a frame, times TIME-FACTOR). Each repetition
# carries a fixed noise of at most ±1%, the same for every call, so that the files are deterministic.
gbjson() {
  awk -v reps="$2" -v factor="$3" '
    function entry(name, r, t, mpix) {
      if (!first) printf ",\n"
      first = 0
      printf "  {\"name\": \"%s\", \"run_name\": \"%s\", \"run_type\": \"iteration\", \"repetitions\": %d, ", name, name, reps
      printf "\"repetition_index\": %d, \"threads\": 1, \"iterations\": 50, \"real_time\": %.6f, ", r, t * 1000
      printf "\"cpu_time\": %.6f, \"time_unit\": \"us\"", t * 400
      if (mpix > 0) printf ", \"MPix_per_s\": %.6f", mpix
      printf "}"
    }
    BEGIN {
      split("-0.010 0.004 -0.006 0.008 0.000 -0.002 0.010 -0.008 0.006", noise, " ")
      first = 1
      printf "{\"context\": {\"host_name\": \"fixture\", \"library_build_type\": \"release\"},\n\"benchmarks\": [\n"
      for (r = 0; r < reps; r++) {
        n = noise[(r % 9) + 1]
        t = 2.0 * (1 + n)
        entry("fill_rate/constant/fp16/256", r, t, 65536 / (t * 1000))
        entry("frame/celtic/fp32/512", r, 17.0 * factor * (1 + n), 0)
      }
      printf ",\n  {\"name\": \"frame/celtic/fp32/512_mean\", \"run_name\": \"frame/celtic/fp32/512\", "
      printf "\"run_type\": \"aggregate\", \"aggregate_name\": \"mean\", \"real_time\": 1, \"cpu_time\": 1, \"time_unit\": \"ms\"}"
      printf "\n]}\n"
    }' >"$1"
}

# record FILE... : records one run (machine "fixture", build Release) into $db.
record() { run perf record --db "$db" --machine fixture --build-config Release --commit "c$((++commit_number))" "$@"; }
commit_number=0
run_count() { sqlite3 "$db" 'SELECT count(*) FROM runs'; }

# A small corpus for the gate's other outcomes: the smoke tests and the light-shader tests.
small_corpus() {
  mkdir -p "$work/corpus"
  cp -r corpus/smoke corpus/lights "$work/corpus/"
}

case "$case_name" in
  perf-check-twenty-percent-slowdown-exit-1-naming-it)
    gbjson "$work/a.json" 9 1.0
    gbjson "$work/b.json" 9 1.2
    record "$work/a.json"; [[ $status -eq 0 ]] || fail "first record exited $status"
    record "$work/b.json"; [[ $status -eq 0 ]] || fail "second record exited $status"
    run perf check --db "$db"
    [[ $status -eq 1 ]] || fail "a 20% slowdown: check exited $status, expected 1"
    # Medians 17 ms and 20.4 ms (the noise list's median is 0); U = 0 of 9 x 9 gives p = 2/C(18,9) = 4.11e-05.
    grep -q '^REGRESSION frame/celtic/fp32/512 real_time: median 17 -> 20.4 (+20.0%), p = 4.11e-05' "$out" ||
      fail "the regression is not named with medians, change and p"
    grep -q '^REGRESSION frame/celtic/fp32/512 cpu_time' "$out" || fail "cpu_time regression not named"
    if grep -q '^REGRESSION fill_rate' "$out"; then fail "the unchanged benchmark is named"; fi ;;
  perf-check-identical-and-two-percent-shift-exit-0)
    gbjson "$work/a.json" 9 1.0
    gbjson "$work/b.json" 9 1.02
    record "$work/a.json"
    run perf check --db "$db"
    [[ $status -eq 0 ]] || fail "a first run: check exited $status"
    grep -q 'nothing to compare' "$out" || fail "a first run does not say there is nothing to compare"
    record "$work/a.json"
    run perf check --db "$db"
    [[ $status -eq 0 ]] || fail "identical distributions: check exited $status"
    grep -q '0 regression(s)' "$out" || fail "identical distributions: no summary line"
    record "$work/b.json"
    run perf check --db "$db" --all
    [[ $status -eq 0 ]] || fail "a 2% shift: check exited $status"
    grep -q '^unchanged frame/celtic/fp32/512 real_time: median 17 -> 17.34 (+2.0%)' "$out" ||
      fail "the 2% shift is not listed as unchanged"
    # Below the 5% minimum effect but above a 1% one: the same runs fail with --min-effect 0.01.
    run perf check --db "$db" --min-effect 0.01
    [[ $status -eq 1 ]] || fail "a 2% shift with --min-effect 0.01: exited $status, expected 1" ;;
  perf-check-window-and-against)
    gbjson "$work/a.json" 9 1.0
    gbjson "$work/b.json" 9 1.2
    record "$work/a.json"; record "$work/a.json"; record "$work/b.json"
    run perf check --db "$db"
    [[ $status -eq 1 ]] || fail "run 3 (slower) against run 2: exited $status, expected 1"
    grep -q '(exact, 9 vs 9 repetitions)' "$out" || fail "not 9 against 9 repetitions"
    run perf check --db "$db" --window 2
    [[ $status -eq 1 ]] || fail "run 3 against runs 1-2 pooled: exited $status, expected 1"
    grep -q '18 vs 9 repetitions' "$out" || fail "the window does not pool 18 repetitions"
    run perf check --db "$db" --run 2
    [[ $status -eq 0 ]] || fail "--run 2 (the same as run 1): exited $status"
    run perf check --db "$db" --run 2 --against 3
    [[ $status -eq 0 ]] || fail "--run 2 --against 3: exited $status"
    grep -q '^improvement frame/celtic/fp32/512 real_time: median 20.4 -> 17 (-16.7%)' "$out" ||
      fail "run 2 against run 3 is not an improvement"
    run perf check --db "$db" --run 9
    [[ $status -eq 1 ]] || fail "--run 9: exited $status"
    grep -q -- '--run 9: no such run' "$err" || fail "--run 9 not explained" ;;
  perf-compare-two-files-and-too-few-repetitions)
    gbjson "$work/a.json" 9 1.0
    gbjson "$work/b.json" 9 1.2
    run perf compare "$work/a.json" "$work/b.json"
    [[ $status -eq 1 ]] || fail "compare of a 20% slowdown exited $status"
    grep -q '^REGRESSION frame/celtic/fp32/512 real_time' "$out" || fail "compare does not name the regression"
    run perf compare "$work/a.json" "$work/a.json"
    [[ $status -eq 0 ]] || fail "compare of identical files exited $status"
    gbjson "$work/c.json" 3 1.0
    gbjson "$work/d.json" 3 1.0
    run perf compare "$work/c.json" "$work/d.json"
    [[ $status -eq 1 ]] || fail "3 repetitions: exited $status, expected 1 (never a pass by default)"
    grep -q 'warning: too few repetitions' "$out" || fail "no warning for too few repetitions"
    run perf compare "$work/c.json" "$work/d.json" --accept-few-repetitions
    [[ $status -eq 0 ]] || fail "3 repetitions accepted: exited $status"
    run perf compare "$work/a.json" "$work/missing.json"
    [[ $status -eq 1 ]] || fail "a missing file exited $status"
    grep -q 'missing.json: cannot read the file' "$err" || fail "the missing file is not named" ;;
  perf-record-malformed-file-stores-nothing)
    gbjson "$work/a.json" 9 1.0
    sed 's/"real_time": \([0-9.]*\), "cpu_time": \([0-9.]*\), "time_unit": "us", "MPix_per_s"/"real_time": "slow", "cpu_time": \2, "time_unit": "us", "MPix_per_s"/' \
      "$work/a.json" >"$work/bad.json"
    record "$work/a.json" "$work/bad.json"
    [[ $status -eq 1 ]] || fail "a malformed file: record exited $status, expected 1"
    grep -q "bad.json: benchmarks\[0\].real_time: expected a number, found \"slow\"; nothing was recorded" "$err" ||
      fail "the error does not name the file and the field"
    [[ ! -e $db ]] || [[ $(run_count) -eq 0 ]] || fail "part of the run was stored"
    printf '{"benchmarks": [' >"$work/truncated.json"
    record "$work/truncated.json"
    [[ $status -eq 1 ]] || fail "truncated JSON: exited $status"
    grep -q 'truncated.json: not valid JSON' "$err" || fail "truncated JSON not named" ;;
  perf-record-concurrent-records-all-land)
    gbjson "$work/a.json" 9 1.0
    record "$work/a.json"  # creates the database
    pids=()
    for i in 1 2 3 4 5 6; do
      "$mpshade" perf record --db "$db" --machine fixture --commit "parallel$i" "$work/a.json" \
        >"$work/record$i.out" 2>&1 &
      pids+=($!)
    done
    for pid in "${pids[@]}"; do wait "$pid" || fail "a concurrent record failed: $(cat "$work"/record*.out)"; done
    [[ $(run_count) -eq 7 ]] || fail "expected 7 runs, found $(run_count)"
    [[ $(sqlite3 "$db" 'SELECT count(*) FROM samples') -eq $((7 * 9 * 5)) ]] || fail "samples of a run are missing" ;;
  perf-record-imports-passcount-conform-and-sweep)
    small_corpus
    run perf passcount --corpus "$work/corpus" --baseline "$work/base.txt" --update --json "$work/counts.json"
    [[ $status -eq 0 ]] || fail "passcount --update exited $status"
    run conform --corpus "$work/corpus" --precision fp32 --filter smoke --json "$work/conform.json"
    [[ $status -eq 0 ]] || fail "conform exited $status"
    run sweep --from "$work/conform.json" -o "$work/sweep"
    [[ $status -eq 0 ]] || fail "sweep exited $status"
    record "$work/counts.json" "$work/conform.json" "$work/sweep/precision_sweep.json"
    [[ $status -eq 0 ]] || fail "record exited $status"
    grep -q 'counts.json (passcount): .* pass counts' "$out" || fail "pass counts not reported"
    [[ $(sqlite3 "$db" 'SELECT count(*) FROM pass_counts') -eq $(grep -vc '^#' "$work/base.txt") ]] ||
      fail "not every pass count was stored"
    [[ $(sqlite3 "$db" "SELECT CAST(value AS INTEGER) FROM samples WHERE benchmark = 'conform/(all)/fp32' AND metric = 'pass'") -eq 2 ]] ||
      fail "the conform summary does not count the 2 smoke tests as passed"
    [[ $(sqlite3 "$db" "SELECT count(*) FROM samples WHERE benchmark LIKE 'sweep/%'") -gt 0 ]] || fail "no sweep rows"
    # A second run with the same counts passes the check; one with a count raised fails it, naming the test.
    record "$work/counts.json"
    run perf check --db "$db"
    [[ $status -eq 0 ]] || fail "same pass counts: check exited $status"
    jq '.counts[0].passes += 1' "$work/counts.json" >"$work/raised.json"
    record "$work/raised.json"
    run perf check --db "$db"
    [[ $status -eq 1 ]] || fail "a raised pass count: check exited $status"
    raised=$(jq -r '.counts[0] | "\(.test) \(.target) \(.precision)"' "$work/counts.json")
    grep -q "^REGRESSION $raised: .* passes" "$out" || fail "the raised pass count ($raised) is not named" ;;
  perf-record-newer-schema-is-refused)
    gbjson "$work/a.json" 9 1.0
    record "$work/a.json"
    sqlite3 "$db" 'UPDATE schema_version SET version = 2'
    record "$work/a.json"
    [[ $status -eq 1 ]] || fail "a newer schema: record exited $status"
    grep -q 'schema version 2 is newer than this mpshade reads (1)' "$err" || fail "the refusal does not say why"
    run perf check --db "$db"
    [[ $status -eq 1 ]] || fail "a newer schema: check exited $status" ;;
  perf-passcount-lowered-baseline-exit-1-naming-the-test)
    # The real gate: the checked-in baseline with one count lowered by one (the first count line).
    line=$(grep -v '^#' perf/baselines/passcounts.txt | head -n 1)
    read -r test target precision passes <<<"$line"
    awk -v t="$test" -v g="$target" -v p="$precision" '$1 == t && $2 == g && $3 == p { $4 = $4 - 1 } { print }' \
      perf/baselines/passcounts.txt >"$work/lowered.txt"
    run perf passcount --baseline "$work/lowered.txt"
    [[ $status -eq 1 ]] || fail "a lowered baseline line: passcount exited $status, expected 1"
    grep -q "^ROSE $test $target $precision: baseline $((passes - 1)), now $passes passes" "$out" ||
      fail "the risen test is not named with both counts"
    grep -q '1 rose, 0 fell, 0 new, 0 gone' "$out" || fail "other counts changed" ;;
  perf-passcount-drops-pass-new-and-gone-are-reported)
    small_corpus
    run perf passcount --corpus "$work/corpus" --baseline "$work/base.txt"
    [[ $status -eq 1 ]] || fail "a missing baseline exited $status"
    grep -q 'base.txt.*cannot read the file' "$err" || fail "the missing baseline is not named"
    run perf passcount --corpus "$work/corpus" --baseline "$work/base.txt" --update
    [[ $status -eq 0 ]] || fail "--update exited $status"
    run perf passcount --corpus "$work/corpus" --baseline "$work/base.txt"
    [[ $status -eq 0 ]] || fail "the fresh baseline does not pass: $status"
    # A count above the truth (the count fell): passes, printing the line to write.
    read -r test target precision passes <<<"$(grep -v '^#' "$work/base.txt" | head -n 1)"
    awk -v t="$test" -v p="$precision" '$1 == t && $3 == p { $4 = $4 + 1 } { print }' "$work/base.txt" >"$work/raised.txt"
    run perf passcount --corpus "$work/corpus" --baseline "$work/raised.txt"
    [[ $status -eq 0 ]] || fail "a count that fell exited $status"
    grep -q "^fell $test $target $precision: baseline $((passes + 1)), now $passes passes; update the baseline line to: $test $target $precision $passes" "$out" ||
      fail "the line to update is not printed"
    # A test missing from the baseline fails; a baseline line of a test no longer in the corpus is reported.
    grep -v "^$test " "$work/base.txt" >"$work/missing.txt"
    echo "nowhere/test gl12 fp16 3" >>"$work/missing.txt"
    run perf passcount --corpus "$work/corpus" --baseline "$work/missing.txt"
    [[ $status -eq 1 ]] || fail "a test missing from the baseline exited $status"
    grep -q "^NEW $test $target $precision: $passes passes, not in the baseline" "$out" || fail "the new test is not named"
    grep -q '^gone nowhere/test gl12 fp16' "$out" || fail "the gone test is not reported"
    # A malformed baseline names file, line and column.
    printf 'smoke/x gl12 fp64 3\n' >"$work/bad.txt"
    run perf passcount --corpus "$work/corpus" --baseline "$work/bad.txt"
    [[ $status -eq 1 ]] || fail "a malformed baseline exited $status"
    grep -q "bad.txt:1:14: error: 'fp64' is not a precision" "$err" || fail "the malformed line is not located" ;;
  perf-usage-errors-exit-2-with-hint)
    run perf
    [[ $status -eq 2 ]] || fail "perf alone exited $status"
    grep -q "^hint: run 'mpshade perf --help'" "$err" || fail "perf alone gives no hint"
    run perf frobnicate
    [[ $status -eq 2 ]] || fail "an unknown perf subcommand exited $status"
    run perf passcount --frobnicate
    [[ $status -eq 2 ]] || fail "an unknown passcount option exited $status"
    grep -q "^hint: run 'mpshade perf passcount --help'" "$err" || fail "the hint does not name perf passcount"
    run perf check --against 1 --window 2
    [[ $status -eq 2 ]] || fail "--against with --window exited $status"
    run perf record
    [[ $status -eq 2 ]] || fail "record without files exited $status"
    run perf compare only-one.json
    [[ $status -eq 2 ]] || fail "compare with one file exited $status"
    run perf dashboard
    [[ $status -eq 2 ]] || fail "dashboard without -o exited $status"
    run perf check --alpha 2
    [[ $status -eq 2 ]] || fail "--alpha 2 exited $status"
    run perf record --date yesterday x.json
    [[ $status -eq 2 ]] || fail "--date yesterday exited $status" ;;
  perf-help-for-every-subcommand)
    run perf --help
    [[ $status -eq 0 ]] || fail "perf --help exited $status"
    for sub in passcount record check compare dashboard; do
      grep -qE "^  $sub( |$)" "$out" || fail "perf --help does not list $sub"
    done
    for sub in passcount record check compare dashboard; do
      run perf "$sub" --help
      [[ $status -eq 0 ]] || fail "perf $sub --help exited $status"
      grep -q "Exit status" "$out" || fail "perf $sub --help does not give the exit status"
    done ;;
  perf-dashboard-writes-a-self-contained-site)
    gbjson "$work/a.json" 9 1.0
    gbjson "$work/b.json" 9 1.2
    record "$work/a.json"; record "$work/b.json"
    run perf dashboard --db "$db" -o "$work/site"
    [[ $status -eq 0 ]] || fail "dashboard exited $status"
    for file in index.html dashboard.js dashboard.css page_common.js page_common.css data.js chart.min.js; do
      [[ -s $work/site/$file ]] || fail "$file not written"
    done
    # No network assets: every src and href is a file beside the page or an anchor.
    if grep -oE '(src|href)="[^"]*"' "$work/site/index.html" | grep -vE '="(#[a-z-]*|[a-z_.]+\.(js|css))"'; then
      fail "the page refers to something that is not beside it"
    fi
    grep -q '"regressions":\[2\]' "$work/site/data.js" || fail "data.js does not flag run 2's regression"
    run perf dashboard --db "$work/none.sqlite" -o "$work/site2"
    [[ $status -eq 1 ]] || fail "a missing history exited $status"
    grep -q 'none.sqlite: no perf history there' "$err" || fail "the missing history is not named" ;;
  perf-dashboard-draws-every-chart-in-chromium)
    # Three runs: a baseline, a 20% slowdown (flagged), and pass counts of the small corpus in two runs.
    small_corpus
    "$mpshade" perf passcount --corpus "$work/corpus" --baseline "$work/base.txt" --update --json "$work/counts.json" \
      >/dev/null || fail "passcount failed"
    jq '.counts[1].passes -= 1' "$work/counts.json" >"$work/fewer.json"
    gbjson "$work/a.json" 9 1.0
    gbjson "$work/b.json" 9 1.2
    record "$work/a.json" "$work/counts.json"
    record "$work/b.json" "$work/fewer.json"
    record "$work/b.json" "$work/fewer.json"
    run perf dashboard --db "$db" -o "$work/site"
    [[ $status -eq 0 ]] || fail "dashboard exited $status"
    source "$(dirname "$0")/page_in_chromium.sh"
    check_page_in_chromium "$work/site/index.html" 4 "$work/dashboard.png"
    if [[ -n ${MPSHADE_DASHBOARD_SCREENSHOT:-} ]]; then cp "$work/dashboard.png" "$MPSHADE_DASHBOARD_SCREENSHOT"; fi ;;
  *)
    fail "unknown case $case_name" ;;
esac
exit 0
