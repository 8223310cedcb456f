# Opens one of mpshade's static pages (the perf dashboard, the sweep report) in headless Chromium and checks
# it the one way both are checked: the page's #status element must say data-state="ok" (each page's script
# counts its charts and the ones that painted, and catches errors), Chromium must log no console message, at
# least MIN_CHARTS charts must be drawn, and a screenshot of the page must be written.
# Source it from a test script (after test_prologue.sh), then: check_page_in_chromium PAGE MIN_CHARTS SCREENSHOT
# [WIDTH,HEIGHT]. Fails the test (fail, from test_prologue.sh) on any problem; sets $page_charts.
check_page_in_chromium() {
  local page=$1 minimum=$2 screenshot=$3 size=${4:-1400,2400}
  local chromium=(chromium --headless --no-sandbox --disable-gpu --allow-file-access-from-files
                  --user-data-dir="$work/chromium-profile" --virtual-time-budget=10000)
  "${chromium[@]}" --enable-logging=stderr --v=0 --dump-dom "file://$page" >"$work/dom.html" 2>"$work/chromium.log"
  grep -o '<div id="status"[^>]*>[^<]*' "$work/dom.html" >"$out" ||
    fail "no status in the page: $(head -c 2000 "$work/chromium.log")"
  grep -q 'data-state="ok"' "$out" || fail "the page reports a failure: $(cat "$out")"
  # The pages log nothing themselves, so any console message (Chromium writes them as "INFO:CONSOLE…" lines,
  # without their level) is a failure; the pages also count console.error calls into data-errors.
  if grep -qE 'CONSOLE|Uncaught' "$work/chromium.log"; then
    fail "console messages: $(grep -E 'CONSOLE|Uncaught' "$work/chromium.log" | head -n 5)"
  fi
  page_charts=$(sed -n 's/.*data-charts="\([0-9]*\)".*/\1/p' "$out")
  [[ ${page_charts:-0} -ge $minimum ]] || fail "only ${page_charts:-0} charts (at least $minimum expected)"
  "${chromium[@]}" --hide-scrollbars --window-size="$size" --screenshot="$screenshot" "file://$page" >/dev/null 2>&1
  [[ $(stat -c %s "$screenshot" 2>/dev/null || echo 0) -gt 20000 ]] || fail "no screenshot written"
}
