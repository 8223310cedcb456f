# The shared start of every command-line test script: `source "$(dirname "$0")/test_prologue.sh" "$@"`.
# Arguments: PATH/TO/mpshade CASE. Gives $mpshade, $case_name, a scratch folder $work (removed on exit),
# $out and $err (the last run's output), run ARGS... (sets $status) and fail MESSAGE (prints both outputs).
set -uo pipefail
mpshade=$1
case_name=$2
work=$(mktemp -d)
out=$work/stdout err=$work/stderr
trap 'rm -rf "$work"' EXIT

fail() { echo "FAIL: $*"; echo "--- stdout"; head -c 4000 "$out"; echo "--- stderr"; head -c 4000 "$err"; exit 1; }
run() { "$mpshade" "$@" >"$out" 2>"$err"; status=$?; }
