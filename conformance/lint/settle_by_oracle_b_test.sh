#!/usr/bin/env bash
# The corpus lint's oracle-(b) settlement on two hand-made tests (testdata/, each argued in its comment): a
# bound-less rgba8 divergence that the emulating simulator bounds with force is settled (exit 0, 2 findings
# settled: divergence-no-bound and null-passes at rgba8), and a test whose reference is the background itself is
# not (exit 1, its null-passes findings kept).
# usage: settle_by_oracle_b_test.sh MPSHADE_CORPUS_LINT TESTDATA_DIR
set -u
lint=$1 data=$2
out=$("$lint" "$data/settled" 2>&1); status=$?
if [[ $status -ne 0 ]] || ! grep -q "settled by oracle (b).*: 2$" <<<"$out"; then
  echo "FAIL: the settled case (exit $status):"; echo "$out"; exit 1
fi
out=$("$lint" "$data/unsettled" 2>&1); status=$?
if [[ $status -ne 1 ]] || ! grep -q "\[null-passes\]" <<<"$out" || ! grep -q "settled by oracle (b).*: 0$" <<<"$out"; then
  echo "FAIL: the unsettled case (exit $status):"; echo "$out"; exit 1
fi
echo "ok: settled 2 findings of the bounded divergence, kept the blank test's"
