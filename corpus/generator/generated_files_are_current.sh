#!/usr/bin/env bash
# ctest corpus.generated-files-are-current: runs the corpus generator into a temporary folder and fails,
# naming each file, where its output differs from the committed corpus/ category folders.
# Usage: generated_files_are_current.sh PATH/TO/mpshade_corpus_generator REPOSITORY_ROOT
set -uo pipefail
generator=$1
root=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

if ! "$generator" "$work" >"$work/generator.log" 2>&1; then
  echo "FAIL: the generator exited with an error:"
  cat "$work/generator.log"
  exit 1
fi
stale=0
for category in language control lighting generated extremes stress; do
  fresh=$work/$category committed=$root/corpus/$category
  mkdir -p "$fresh"
  [[ -d $committed ]] || { echo "not committed: corpus/$category/ (the whole folder)"; stale=$((stale + 1)); continue; }
  # One diff per folder (a cmp per file takes minutes): new, missing and changed files are all stale.
  while IFS= read -r line; do
    case "$line" in
      "Only in $fresh: "*) echo "not committed (new in the generator's output): corpus/$category/${line#"Only in $fresh: "}" ;;
      "Only in $committed: "*) echo "committed but no longer generated: corpus/$category/${line#"Only in $committed: "}" ;;
      "Files "*) name=${line#"Files $fresh/"}; echo "differs from the generator's output: corpus/$category/${name%% and *}" ;;
      *) echo "$line" ;;
    esac
    stale=$((stale + 1))
  done < <(diff -rq "$fresh" "$committed")
done
if ((stale > 0)); then
  echo "FAIL: $stale generated corpus files are not current; regenerate with"
  echo "  cmake --build --preset default --target mpshade_corpus_generator && build/bin/mpshade_corpus_generator corpus"
  exit 1
fi
echo "PASS: every generated corpus file is current"
