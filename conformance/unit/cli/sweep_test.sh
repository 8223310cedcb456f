#!/usr/bin/env bash
# mpshade sweep (issue 20): configurations and folding, the advisor's figures in the report, the report folder
# (whole or not at all, never over foreign files), reproducibility, usage and input errors, and (nightly) the
# page drawn in headless Chromium.
# Usage: sweep_test.sh PATH/TO/mpshade CASE   (run from the repository root)
source "$(dirname "$0")/test_prologue.sh" "$@"

# A three-test corpus. basic/quarter: FB = 0.25, exact at fp16/fp32, 64/255 at rgba8 (0.25·255 = 63.75 rounds to
# 64), no table. basic/half: 0.5, rgba8 stores 128/255. tables/root: isl+ sqrt of a varying ramp, compiled
# through a sqrt lookup table whose size is the --lut-size, so its 64- and 256-entry programs differ.
small_corpus() {
  mkdir -p "$work/corpus/basic" "$work/corpus/tables"
  printf '[test]\npurpose: a constant\n\n[scene]\nsize: 8x8\n\n[surface]\nsurface s() { FB = 0.25; }\n\n[expect fp16 fp32]\nmax-abs: 0\n\n[expect rgba8]\nmax-abs: 0.001\n' \
    >"$work/corpus/basic/quarter.shader_test"
  printf '[test]\npurpose: a constant\n\n[scene]\nsize: 8x8\n\n[surface]\nsurface s() { FB = 0.5; }\n\n[expect all]\nmax-abs: 0.002\n' \
    >"$work/corpus/basic/half.shader_test"
  # The bounds: sqrt through a table on the ramp's [0, 1]; 0.05 at every precision holds a 64-entry table's
  # interpolation error near 0 (√ is steep there: between entries 0 and 1/63, the chord is off by at most
  # √(1/63)/4 ≈ 0.031) and rgba8's rounding.
  printf '[test]\npurpose: an isl+ table\ndialect: isl+\n\n[scene]\nsize: 16x16\n\n[surface]\nsurface s() { varying color n = texture("ramp"); FB = sqrt(n); }\n\n[expect all]\nmax-abs: 0.05\n' \
    >"$work/corpus/tables/root.shader_test"
}
sweep_small() {
  run sweep --corpus "$work/corpus" --precisions rgba8,fp32 --lut-sizes 64,256 --cost-models passes,time \
    --repetitions 2 -j2 -o "$1"
}

case "$case_name" in
  sweep-configurations-fold-and-advise)
    small_corpus
    sweep_small "$work/report"
    [[ $status -eq 0 ]] || fail "sweep exited $status"
    csv="$work/report/sweep.csv"
    for file in index.html sweep.js sweep.css chart.min.js data.js sweep.json sweep.csv precision_sweep.md; do
      [[ -s "$work/report/$file" ]] || fail "$file missing"
    done
    # 3 tests × 2 precisions × 2 table sizes × 2 cost models = 24 rows and a header.
    [[ $(wc -l <"$csv") -eq 25 ]] || fail "CSV: $(wc -l <"$csv") lines, 25 expected"
    python3 - "$csv" "$work/report/sweep.json" <<'PY' || fail "folding or figures wrong"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
by = {(r["test"], r["precision"], r["lut_size"], r["cost_model"]): r for r in rows}
# A constant has no table: every other configuration of a precision is folded into its first one.
for test in ("basic/quarter", "basic/half"):
    for p in ("rgba8", "fp32"):
        assert by[(test, p, "64", "passes")]["folded_into"] == "", (test, p)
        for lut, model in (("64", "time"), ("256", "passes"), ("256", "time")):
            assert by[(test, p, lut, model)]["folded_into"] == p + " lut 64 passes", (test, p, lut, model)
# The table test's 256-entry program is another program: it ran.
for p in ("rgba8", "fp32"):
    assert by[("tables/root", p, "256", "passes")]["folded_into"] == "", p
# Hand-derived losses: rgba8 stores 0.25 as 64/255 and 0.5 as 128/255; fp32 is exact.
assert abs(float(by[("basic/quarter", "rgba8", "64", "passes")]["max_abs"]) - (64 / 255 - 0.25)) < 1e-6
assert abs(float(by[("basic/half", "rgba8", "64", "passes")]["max_abs"]) - (128 / 255 - 0.5)) < 1e-6
assert float(by[("basic/quarter", "fp32", "64", "passes")]["max_abs"]) == 0
# The advisor: every configuration of the constants meets their bounds (rgba8's 0.00098 < 0.001 and 0.00196 <
# 0.002), so each test has one cheapest pick and the category counts sum to its 2 tests.
data = json.load(open(sys.argv[2]))
for test in data["tests"]:
    assert sum(1 for r in rows if r["test"] == test["test"] and r["cheapest"] == "1") == (1 if test["cheapest"] is not None else 0)
basic = next(c for c in data["categories"] if c["category"] == "basic")
assert basic["tests"] == 2 and basic["rgba8"] + basic["fp16"] + basic["fp32"] + basic["without_adequate"] == 2, basic
assert basic["fp16"] == 0  # fp16 was not swept
# Provenance: commit, machine, GL and every option.
p = data["provenance"]
assert p["commit"] and p["machine"] and "llvmpipe" in p["gl_renderer"], p
assert p["options"]["lut_sizes"] == [64, 256] and p["options"]["cost_models"] == ["passes", "time"], p["options"]
# The extremes table: the format probe beside IEEE 754; 70000 overflows binary16 to inf by IEEE.
row = next(r for r in data["extremes"] if r["name"].startswith("70000"))
assert row["values"][1]["expected"] == "inf", row
PY
    grep -q '^## Cheapest adequate precision' "$work/report/precision_sweep.md" || fail "no advice in the Markdown"
    grep -q '^| basic | 2 |' "$out" || fail "stdout has no advice row for basic"
    # No network assets: nothing the page loads names a scheme.
    if grep -qE '(src|href)="(https?:)?//' "$work/report/index.html"; then fail "index.html loads from the network"; fi
    # The worst offenders' images: PNGs written through the display transform.
    png=$(jq -r '.gallery[0].heatmap' "$work/report/sweep.json")
    [[ -n $png && $(head -c 4 "$work/report/$png" | od -An -c | tr -d ' ') == '211PNG' ]] || fail "no heatmap PNG ($png)"
    [[ ! -e "$work/.report.partial-"* ]] || fail "a temporary folder was left" ;;
  sweep-same-command-same-numbers)
    # Everything but timings (and the choices that rest on them) is the same in a second run.
    small_corpus
    sweep_small "$work/a"
    [[ $status -eq 0 ]] || fail "first sweep exited $status"
    sweep_small "$work/b"
    [[ $status -eq 0 ]] || fail "second sweep exited $status"
    strip='[.tests[] | {test, points: [.points[] | del(.time_ms)]}]'
    diff <(jq -S "$strip" "$work/a/sweep.json") <(jq -S "$strip" "$work/b/sweep.json") >"$work/diff" ||
      fail "the figures differ: $(head -c 1500 "$work/diff")"
    [[ $(jq '[.tests[].points[]] | length' "$work/a/sweep.json") -eq 24 ]] || fail "not 24 points"
    # A second report replaces the first whole.
    sweep_small "$work/a"
    [[ $status -eq 0 ]] || fail "a sweep over an earlier report exited $status" ;;
  sweep-usage-errors-exit-2-with-hint)
    small_corpus
    for args in "--precisions fp64" "--precisions fp16,fp16" "--lut-sizes 1" "--lut-sizes 64,x" \
                "--cost-models fast" "--targets gl20" "--budget flip=0.1" "--budget flip-mean=-1" \
                "--precision fp16 --precisions fp32" "--from x.json --lut-sizes 64"; do
      # shellcheck disable=SC2086
      run sweep --corpus "$work/corpus" $args -o "$work/report"
      [[ $status -eq 2 ]] || fail "'$args' exited $status, 2 expected"
      option=${args%% *}
      [[ $option == --precision ]] && option=--precisions
      [[ $option == --from ]] && option=--from
      grep -q -- "error: .*$option" "$err" || fail "'$args': the message does not name $option"
      grep -q '^hint: ' "$err" || fail "'$args': no hint line"
      [[ ! -e "$work/report" ]] || fail "'$args' wrote a report"
    done
    grep -q "gl12" <(run sweep --corpus "$work/corpus" --targets gl20 -o "$work/report"; cat "$err") ||
      fail "--targets does not name the target there is" ;;
  sweep-input-errors-exit-1-naming-the-input)
    small_corpus
    run sweep --corpus "$work/corpus" basic/missing -o "$work/report"
    [[ $status -eq 1 ]] || fail "an unknown test exited $status"
    grep -q "basic/missing" "$err" || fail "the unknown test is not named"
    run sweep --from "$work/none.json" -o "$work/report"
    [[ $status -eq 1 ]] || fail "a missing --from exited $status"
    grep -q "none.json" "$err" || fail "the missing file is not named"
    # A folder holding other files is never replaced by a report.
    mkdir -p "$work/mine" && echo keep >"$work/mine/notes.txt"
    run sweep --corpus "$work/corpus" basic/quarter --precisions fp32 -o "$work/mine"
    [[ $status -eq 1 ]] || fail "a foreign folder exited $status"
    grep -q "notes.txt" "$err" || fail "the foreign file is not named"
    [[ $(ls "$work/mine") == notes.txt && $(cat "$work/mine/notes.txt") == keep ]] || fail "the folder changed" ;;
  sweep-page-draws-every-chart-in-chromium)
    small_corpus
    sweep_small "$work/report"
    [[ $status -eq 0 ]] || fail "sweep exited $status"
    source "$(dirname "$0")/page_in_chromium.sh"
    # Charts: the shares, one scatter per category (2), the one-test scatter, error against passes: 5.
    check_page_in_chromium "$work/report/index.html" 5 "$work/sweep.png" 1400,3200
    grep -q 'class="case"' "$work/dom.html" || fail "no worst-offender image in the page"
    if [[ -n ${MPSHADE_SWEEP_SCREENSHOT:-} ]]; then cp "$work/sweep.png" "$MPSHADE_SWEEP_SCREENSHOT"; fi ;;
  sweep-page-counts-the-cheapest-target)
    # Two targets: the Markdown and the page count each test's cheapest adequate configuration by its target.
    small_corpus
    run sweep --corpus "$work/corpus" --precisions fp32 --targets gl12,combiners -j2 -o "$work/report"
    [[ $status -eq 0 ]] || fail "sweep exited $status"
    grep -q '^## Cheapest adequate target' "$work/report/precision_sweep.md" || fail "no table by target in the Markdown"
    grep -q '| (all) | .* | .* | .* | .* |' <(sed -n '/Cheapest adequate target/,$p' "$work/report/precision_sweep.md") ||
      fail "the table by target has no (all) row"
    source "$(dirname "$0")/page_in_chromium.sh"
    check_page_in_chromium "$work/report/index.html" 3 "$work/sweep.png" 1400,3200
    grep -q 'id="advice-target-table"' "$work/dom.html" || fail "no table by target in the page" ;;
  *)
    fail "unknown case $case_name" ;;
esac
exit 0
