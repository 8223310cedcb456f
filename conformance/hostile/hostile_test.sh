#!/usr/bin/env bash
# The hostile-input suite (issue 17): inputs an adversarial user would try against every subcommand, one case
# a line, grouped by the class of problem each once caused or could cause — crash, data loss, unbounded run,
# wrong exit code, silent wrong result, unclear error. Every case asserts the exit status, a message (extended
# regular expression, on stderr and stdout together; '' for a success whose output is checked after it), that no process died by a signal, and that no file that
# existed before it changed or gained a stray temporary (the guard folder's checksums, and the devices).
# Usage: hostile_test.sh PATH/TO/mpshade SHARD SHARDS — runs the cases whose number modulo SHARDS is SHARD, so
# ctest can run the shards side by side.
set -uo pipefail
mpshade=$1 shard=${2:-0} shards=${3:-1}
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'umount "$work/tiny" 2>/dev/null; rm -rf "$work"' EXIT
G=$work/guard  # inputs and earlier outputs: nothing here may change
W=$work/out    # where cases may write
mkdir -p "$G" "$W"

# ---- Inputs ----------------------------------------------------------------------------------------------
cat >"$G/ok.isl" <<'EOF'
surface grey() {
  FB = color(0.25, 0.5, 0.75, 1);
}
EOF
cat >"$G/lit.isl" <<'EOF'
surface lit() {
  FB = diffuse();
}
EOF
cat >"$G/light.isl" <<'EOF'
distantlight warm() {
  FB = color(1, 0.8, 0.6, 1);
}
EOF
printf 'surface deep() {\n  repeat (5000) FB *= 0.999;\n}\n' >"$G/repeat5000.isl"
printf 'surface deep() {\n  FB = color(1, 1, 1, 1);\n  repeat (5000) FB *= 0.999;\n}\n' >"$G/repeat5000_white.isl"
printf 'surface huge() {\n  repeat (300000) FB *= 0.999;\n}\n' >"$G/repeat300000.isl"
printf 'surface forever() {\n  repeat (1e12) FB *= 0.999;\n}\n' >"$G/repeat_forever.isl"
printf 'surface s() {\n  FB = color(1, 0, 0, 1)\n}\n' >"$G/syntax.isl"
printf 'surface s() {\n  FB = \0color(1, 0, 0, 1);\n}\n' >"$G/nul.isl"
head -c 3000 /dev/urandom >"$G/garbage.isl" 2>/dev/null || printf '\x89PNG\r\n\x1a\n\xff\xfe' >"$G/garbage.isl"
: >"$G/empty.isl"
printf '#include "b.h"\n' >"$G/a.h"
printf '#include "a.h"\n' >"$G/b.h"
printf '#include "a.h"\nsurface s() { FB = color(1, 1, 1, 1); }\n' >"$G/cycle.isl"
printf '#include "/dev/zero"\nsurface s() { FB = color(1, 1, 1, 1); }\n' >"$G/include_device.isl"
{ printf 'surface s() {\n  FB = color('; for _ in $(seq 3000); do printf '('; done; printf '1'
  for _ in $(seq 3000); do printf ')'; done; printf ', 0, 0, 1);\n}\n'; } >"$G/parens.isl"
{ printf 'surface s() {\n  FB = color(1'; for _ in $(seq 1500); do printf ' + 0.0001'; done; printf ', 0, 0, 1);\n}\n'; } \
  >"$G/long_chain.isl"
head -c $((2 * 1024 * 1024)) /dev/zero | tr '\0' ' ' >"$G/two_mib.isl"
printf 'surface s() {\n  FB = color(1, 1, 1, 1);\n}\n' >>"$G/two_mib.isl"
# The spec's local uniform colour array filled element by element, then a lookup table (issue 17).
cat >"$G/array_lookup.isl" <<'EOF'
surface lut() {
  uniform color t[3];
  t[0] = color(0, 0, 1, 1);
  t[1] = color(0, 1, 0, 1);
  t[2] = color(1, 0, 0, 1);
  FB = texture("ramp");
  FB = lookup(t);
}
EOF
cat >"$G/hdr_sqrt.islp" <<'EOF'
surface root() {
  FB = sqrt(texture("hdr"));
}
EOF
cat >"$G/nonfinite.islp" <<'EOF'
surface odd() {
  FB = color(sqrt(-1), 1 / 0, -1 / 0, 1);
}
EOF
cat >"$G/allnan.islp" <<'EOF'
surface nans() {
  FB = color(sqrt(-1), sqrt(-1), sqrt(-1), 1);
}
EOF
cat >"$G/ok.shader_test" <<'EOF'
[test]
purpose: a constant colour
dialect: isl

[scene]
size: 8x8
geometry: quad

[surface]
surface grey() {
  FB = color(0.25, 0.5, 0.75, 1);
}

[expect all]
max-abs: 0.01
EOF
printf '[test]\npurpose: broken\n[scene]\nsize: banana\n' >"$G/bad.shader_test"
mkdir -p "$G/badcorpus/x" "$G/okcorpus/smoke" "$G/textures"
cp "$G/bad.shader_test" "$G/badcorpus/x/bad.shader_test"
for copy in 1 2 3; do cp "$G/ok.shader_test" "$G/okcorpus/smoke/ok$copy.shader_test"; done
printf 'precious earlier output\n' >"$G/previous.exr"
printf 'precious earlier png\n' >"$G/previous.png"
printf 'precious stats\n' >"$G/previous.json"
printf '{"cases": 3}\n' >"$G/bad_results.json"
mkfifo "$G/fifo" "$G/fifo.exr" "$G/fifo.png"
cp "$G/ok.isl" "$G/shader.exr"
mkdir -p "$G/textures/hdr.exr.d"
if command -v oiiotool >/dev/null; then
  oiiotool --pattern constant:color=4,4,4,1 8x8 4 -d float -o "$G/textures/hdr.exr" >/dev/null 2>&1
  oiiotool --pattern constant:color=0.5,0.5,0.5,1 17000x1 4 -d half -o "$G/textures/wide.exr" >/dev/null 2>&1
  oiiotool --pattern constant:color=0.5,0.5,0.5,1 8x4 4 -d float -o "$G/other_size.exr" >/dev/null 2>&1
fi
cat >"$G/wide.isl" <<'EOF'
surface wide() {
  FB = texture("wide");
}
EOF
nine_lights=()
for i in $(seq 9); do nine_lights+=(--light "distant:$i,1,2:0.1,0.1,0.1"); done
"$mpshade" ref --shader "$G/nonfinite.islp" --dialect isl+ --size 4x4 -o "$G/nonfinite.exr" >/dev/null 2>&1
"$mpshade" ref --shader "$G/allnan.islp" --dialect isl+ --size 4x4 -o "$G/allnan.exr" >/dev/null 2>&1
"$mpshade" ref --shader "$G/ok.isl" --size 4x4 -o "$G/grey.exr" >/dev/null 2>&1

snapshot() {
  (cd "$G" && find . -type f -print0 | sort -z | xargs -0 sha256sum; find . | sort | sha256sum)
  stat -c '%n %F' /dev/null /dev/full /dev/zero
}
before=$(snapshot)

# ---- The runner --------------------------------------------------------------------------------------------
number=0 passed=0 failed=0 failures="" last_passed=false
out=$work/output
# t CLASS NAME STATUS REGEX -- ARGS...: one case. ARGS run under `timeout`; a leading "env:VAR=value" and
# "limit:KIB" (the file size limit, SIGXFSZ ignored so writes fail with EFBIG, as on a full disk) set up the run.
t() {
  local class=$1 name=$2 want=$3 regex=$4
  shift 5
  number=$((number + 1))
  ((number % shards == shard)) || return 0
  local size_limit=unlimited
  if [[ ${1:-} == limit:* ]]; then size_limit=${1#limit:}; shift; fi
  rm -rf "$W" && mkdir -p "$W"
  (trap '' XFSZ; ulimit -f "$size_limit"; exec timeout 60 "$mpshade" "$@") >"$out" 2>&1
  local status=$?
  local problem=""
  if ((status == 124)); then problem="timed out (unbounded)"
  elif ((status > 128)); then problem="died by signal $((status - 128))"
  elif ((status != want)); then problem="exited $status, expected $want"
  elif [[ -n $regex ]] && ! grep -qE -- "$regex" "$out"; then problem="message does not match /$regex/"
  fi
  local now
  now=$(snapshot)
  if [[ -z $problem && $now != "$before" ]]; then
    problem="an existing file changed: $(diff <(echo "$before") <(echo "$now") | head -5 | tr '\n' ' ')"
    before=$now
  fi
  last_passed=false
  if [[ -z $problem ]]; then
    passed=$((passed + 1)) last_passed=true
  else
    failed=$((failed + 1))
    failures+="FAIL #$number [$class] $name: $problem"$'\n'"    mpshade $*"$'\n'"$(head -c 600 "$out" | sed 's/^/    | /')"$'\n'
    echo "FAIL #$number [$class] $name: $problem"
  fi
}
# c NAME CONDITION-COMMAND...: an extra assertion on the last case's results (counted with it).
c() {
  ((number % shards == shard)) && $last_passed || return 0
  local name=$1
  shift
  if ! "$@" >/dev/null 2>&1; then
    failed=$((failed + 1)) passed=$((passed - 1)) last_passed=false
    failures+="FAIL #$number (after) $name"$'\n'"$(head -c 600 "$out" | sed 's/^/    | /')"$'\n'
    echo "FAIL #$number (after) $name"
  fi
}
is_char_device() { [[ -c $1 ]]; }
no_temporaries() { [[ -z $(find "$G" "$W" -name '.*.tmp-*' -print -quit) ]]; }
exr_value_near() {  # FILE VALUE: every R of FILE within 1e-3 of VALUE (oiiotool's statistics)
  local stats
  stats=$(oiiotool --stats "$1" 2>/dev/null | grep -E 'Stats (Min|Max):' | head -2)
  python3 - "$2" "$stats" <<'PY'
import sys, re
want = float(sys.argv[1])
values = [float(line.split(':')[1].split()[0]) for line in sys.argv[2].strip().splitlines()]
sys.exit(0 if values and all(abs(v - want) < 1e-3 for v in values) else 1)
PY
}

# ---- check ---------------------------------------------------------------------------------------------------
t unbounded check-dev-zero 1 'not a regular file' -- check /dev/zero
t unbounded check-fifo 1 'not a regular file' -- check "$G/fifo"
t unclear check-folder 1 'is a folder' -- check "$G"
t unclear check-missing 1 'No such file' -- check "$G/missing.isl"
t unbounded check-over-input-limit 1 'over the input size limit of 1 MiB.*--max-input-mb' -- check --max-input-mb 1 "$G/two_mib.isl"
t wrong-exit check-input-limit-raised 0 '' -- check --max-input-mb 3 "$G/two_mib.isl"
t wrong-exit check-input-limit-zero 2 'hint:' -- check --max-input-mb 0 "$G/ok.isl"
t wrong-exit check-input-limit-negative 2 'hint:' -- check --max-input-mb -5 "$G/ok.isl"
t wrong-exit check-input-limit-text 2 'hint:' -- check --max-input-mb lots "$G/ok.isl"
t unclear check-syntax 1 'syntax.isl:3:1: error' -- check "$G/syntax.isl"
t crash check-nul-bytes 1 'nul.isl:2:[0-9]+: error' -- check "$G/nul.isl"
t crash check-binary-garbage 1 'garbage.isl:[0-9]+:[0-9]+: (fatal )?error' -- check "$G/garbage.isl"
t unclear compile-empty-file 1 'empty.isl: error: defines no shader' -- compile "$G/empty.isl"
t unbounded check-include-cycle 1 'cycle|include' -- check "$G/cycle.isl"
t unbounded check-include-device 1 'not a regular file' -- check "$G/include_device.isl"
t crash check-deep-parentheses 1 'too deep' -- check "$G/parens.isl"
t crash check-long-chain 1 'too deep' -- check "$G/long_chain.isl"
t wrong-exit check-no-file 2 'hint:' -- check
t wrong-exit check-bad-dialect 2 'hint:' -- check --dialect klingon "$G/ok.isl"
t wrong-exit check-repeat-5000 0 '' -- check "$G/repeat5000.isl"

# ---- compile -------------------------------------------------------------------------------------------------
t crash compile-repeat-5000 0 '^4999 geom' -- compile "$G/repeat5000.isl"
t unbounded compile-repeat-300000 1 'repeat300000.isl:2:.*200000' -- compile "$G/repeat300000.isl"
t unbounded compile-repeat-forever 1 'repeat_forever.isl:2:.*200000' -- compile "$G/repeat_forever.isl"
t wrong-exit compile-light-shader-alone 0 '^  0 geom' -- compile "$G/light.isl"
t unbounded compile-dev-zero 1 'not a regular file' -- compile /dev/zero
t unclear compile-missing 1 'missing.isl.*No such file' -- compile "$G/missing.isl"
t wrong-exit compile-no-file 2 'hint:' -- compile
t wrong-exit compile-bad-precision 2 'hint:' -- compile --precision fp64 "$G/ok.isl"
t unclear compile-negative-frame 1 '--frame' -- compile --frame -1 "$G/ok.isl"
t unclear compile-bad-param 1 '--param' -- compile --param '=3' "$G/ok.isl"
t silent-wrong compile-array-lookup 0 'lookup' -- compile "$G/array_lookup.isl"
t wrong-exit compile-lut-too-small 2 'hint:' -- compile --lut-size 1 "$G/ok.isl"

# ---- render: outputs -----------------------------------------------------------------------------------------
t data-loss render-to-dev-full 1 "-o '/dev/full'.*a device" -- render --shader "$G/ok.isl" --precision fp32 -o /dev/full
c "/dev/full is still a device" is_char_device /dev/full
t data-loss render-to-dev-null 1 "-o '/dev/null'.*a device" -- render --shader "$G/ok.isl" --precision fp32 -o /dev/null
c "/dev/null is still a device" is_char_device /dev/null
t data-loss render-png-to-dev-null 1 "--png '/dev/null'.*a device" -- render --shader "$G/ok.isl" --precision fp32 -o "$W/a.exr" --png /dev/null
c "nothing written when an output is refused" test ! -e "$W/a.exr"
t data-loss render-stats-to-dev-full 1 "--stats '/dev/full'" -- render --shader "$G/ok.isl" --precision fp32 -o "$W/a.exr" --stats /dev/full
t data-loss render-to-folder 1 'is a folder' -- render --shader "$G/ok.isl" --precision fp32 -o "$G"
t data-loss render-to-fifo 1 'named pipe' -- render --shader "$G/ok.isl" --precision fp32 -o "$G/fifo"
t data-loss render-over-its-shader 1 'is also an input' -- render --shader "$G/ok.isl" --precision fp32 -o "$G/ok.isl"
t data-loss render-over-its-test-file 1 'is also an input' -- render "$G/ok.shader_test" --precision fp32 -o "$W/a.exr" --stats "$G/ok.shader_test"
t data-loss render-over-its-light 1 'is also an input' -- render --shader "$G/lit.isl" --light "$G/light.isl" --precision fp32 -o "$W/a.exr" --png "$G/light.isl"
t data-loss render-two-outputs-one-file 1 'names the same file' -- render --shader "$G/ok.isl" --precision fp32 -o "$W/a.exr" --stats "$W/./a.exr"
t unclear render-into-missing-folder 1 'does not exist' -- render --shader "$G/ok.isl" --precision fp32 -o "$W/no/such/a.exr"
t data-loss render-full-disk-keeps-previous 1 "previous.exr.*(File too large|No space)" -- limit:1 render --shader "$G/ok.isl" --precision fp32 --size 256x256 -o "$G/previous.exr"
c "no temporary left behind" no_temporaries
t data-loss render-dump-passes-onto-file 1 '--dump-passes' -- render --shader "$G/ok.isl" --precision fp32 -o "$W/a.exr" --dump-passes "$G/ok.isl"

# ---- render: limits and scenes -------------------------------------------------------------------------------
t wrong-exit render-nine-lights 1 "lit.isl:2: error: .*9 lights, over the executor's limit of 8" -- render --shader "$G/lit.isl" --geometry sphere "${nine_lights[@]}" --precision fp32 -o "$W/a.exr"
c "nothing written over a limit" test ! -e "$W/a.exr"
t unbounded render-huge-image 1 'over the limit of 4096 MiB \(--max-memory-mb\)' -- render --shader "$G/ok.isl" --precision fp32 --size 16384x16384 -o "$W/a.exr"
t unbounded render-memory-limit-small 1 'over the limit of 1 MiB \(--max-memory-mb\)' -- render --shader "$G/ok.isl" --precision fp32 --size 1024x1024 --max-memory-mb 1 -o "$W/a.exr"
t unclear render-size-zero 1 "--size '0x0'" -- render --shader "$G/ok.isl" --precision fp32 --size 0x0 -o "$W/a.exr"
t unclear render-size-too-wide 1 "--size '99999x1'" -- render --shader "$G/ok.isl" --precision fp32 --size 99999x1 -o "$W/a.exr"
t unclear render-size-negative 1 "--size" -- render --shader "$G/ok.isl" --precision fp32 --size -4x4 -o "$W/a.exr"
t wrong-exit render-lut-over-gl-limit 1 'hdr_sqrt.islp:2: error: .*GL_MAX_TEXTURE_SIZE.*--lut-size' -- render --shader "$G/hdr_sqrt.islp" --texture-dir "$G/textures" --precision fp32 --size 8x8 --lut-size 65536 -o "$W/a.exr"
t wrong-exit render-texture-over-gl-limit 1 'wide.isl:2: error: texture "wide" is 17000x1.*GL_MAX_TEXTURE_SIZE' -- render --shader "$G/wide.isl" --texture-dir "$G/textures" --precision fp32 --size 8x8 -o "$W/a.exr"
t crash render-repeat-5000 0 '' -- render --shader "$G/repeat5000_white.isl" --precision fp32 --size 4x4 -o "$W/a.exr"
c "5000 multiplies by 0.999 give 0.999^5000 = 0.00672" exr_value_near "$W/a.exr" 0.00672
t unbounded render-repeat-300000 1 '200000' -- render --shader "$G/repeat300000.isl" --precision fp32 --size 4x4 -o "$W/a.exr"
t silent-wrong render-light-as-surface 1 'light.isl.*light shader' -- render --shader "$G/light.isl" --precision fp32 -o "$W/a.exr"
t silent-wrong render-surface-as-light 1 'ok.isl.*not a light shader' -- render --shader "$G/lit.isl" --light "$G/ok.isl" --precision fp32 -o "$W/a.exr"
# sqrt of a constant-4 EXR is 2 (the value range comes from the texture, not an assumed [0, 1]).
t silent-wrong render-sqrt-of-hdr-texture 0 '' -- render --shader "$G/hdr_sqrt.islp" --texture-dir "$G/textures" --precision fp32 --size 8x8 -o "$W/a.exr"
c "sqrt(4) = 2 at fp32" exr_value_near "$W/a.exr" 2
# t = {blue, green, red} looked up by the ramp: at s = 0 the first entry, so the R channel runs from 0 (blue)
# to 1 (red) across the quad, never "used before it has a value".
t silent-wrong render-array-lookup 0 '' -- render --shader "$G/array_lookup.isl" --precision fp32 --size 8x8 -o "$W/a.exr"
t wrong-exit render-test-file-and-shader 2 'hint:' -- render "$G/ok.shader_test" --shader "$G/ok.isl" --precision fp32 -o "$W/a.exr"
t wrong-exit render-no-shader 2 'hint:' -- render --precision fp32 -o "$W/a.exr"
t wrong-exit render-negative-texture-budget 2 'hint:' -- render --shader "$G/ok.isl" --precision fp32 --max-texture-mb -1 -o "$W/a.exr"
t wrong-exit render-zero-memory-limit 2 'hint:' -- render --shader "$G/ok.isl" --precision fp32 --max-memory-mb 0 -o "$W/a.exr"
t unclear render-texture-dir-is-device 1 "--texture-dir '/dev/null': not a folder" -- render --shader "$G/ok.isl" --precision fp32 --texture-dir /dev/null -o "$W/a.exr"
t unclear render-unknown-texture 1 'hdr_sqrt.islp:2: error: unknown texture "hdr"' -- render --shader "$G/hdr_sqrt.islp" --precision fp32 -o "$W/a.exr"
t unbounded render-test-file-dev-zero 1 'not a regular file' -- render /dev/zero --precision fp32 -o "$W/a.exr"
t unclear render-test-file-missing 1 'missing.shader_test.*No such file' -- render "$G/missing.shader_test" --precision fp32 -o "$W/a.exr"
t unclear render-test-file-garbage 1 'bad.shader_test:[0-9]+' -- render "$G/bad.shader_test" --precision fp32 -o "$W/a.exr"
t unclear render-shader-dev-zero 1 'not a regular file' -- render --shader /dev/zero --precision fp32 -o "$W/a.exr"
t unclear render-unknown-param 1 "has no parameter 'nothing'" -- render --shader "$G/ok.isl" --param nothing=1 --precision fp32 -o "$W/a.exr"
t unclear render-light-bad-spec 1 "--light 'distant:1,2'" -- render --shader "$G/lit.isl" --light distant:1,2 --precision fp32 -o "$W/a.exr"
t wrong-exit render-bad-precision 2 'hint:' -- render --shader "$G/ok.isl" --precision fp64 -o "$W/a.exr"

# ---- ref -----------------------------------------------------------------------------------------------------
t data-loss ref-to-fifo 1 "-o '$G/fifo.exr'.*named pipe" -- ref --shader "$G/ok.isl" -o "$G/fifo.exr"
t data-loss ref-png-to-fifo 1 "--png '$G/fifo.png'.*named pipe" -- ref --shader "$G/ok.isl" -o "$W/a.exr" --png "$G/fifo.png"
t data-loss ref-over-its-shader 1 'is also an input' -- ref --shader "$G/shader.exr" -o "$G/shader.exr"
t data-loss ref-full-disk-keeps-previous 1 "previous.exr.*(File too large|No space)" -- limit:1 ref --shader "$G/ok.isl" --size 256x256 -o "$G/previous.exr"
t unbounded ref-huge-image 1 'memory limit.*--max-memory-mb' -- ref --shader "$G/ok.isl" --size 16384x16384 -o "$W/a.exr"
t silent-wrong ref-light-as-surface 1 'light.isl.*light shader' -- ref --shader "$G/light.isl" -o "$W/a.exr"
t wrong-exit ref-png-as-exr 2 'hint:' -- ref --shader "$G/ok.isl" -o "$W/a.png"
t unbounded ref-repeat-forever 1 '200000|did not finish' -- ref --shader "$G/repeat_forever.isl" --size 2x2 -o "$W/a.exr"
t crash ref-repeat-5000 0 'wrote' -- ref --shader "$G/repeat5000_white.isl" --size 2x2 -o "$W/a.exr"
t silent-wrong ref-sqrt-of-hdr-texture 0 'wrote' -- ref --shader "$G/hdr_sqrt.islp" --texture-dir "$G/textures" --size 8x8 -o "$W/a.exr"
c "the reference gives sqrt(4) = 2" exr_value_near "$W/a.exr" 2
t unbounded ref-texture-is-folder 1 'hdr' -- ref --shader "$G/hdr_sqrt.islp" --texture-dir "$G/textures/hdr.exr.d" --size 8x8 -o "$W/a.exr"

# ---- diff ----------------------------------------------------------------------------------------------------
t silent-wrong diff-nonfinite-classes 0 '16 differing in class' -- diff "$G/nonfinite.exr" "$G/allnan.exr"
t silent-wrong diff-nonfinite-not-identical 0 '"identical":false' -- diff --json "$G/nonfinite.exr" "$G/allnan.exr"
t silent-wrong diff-same-nonfinite-identical 0 '0 differing in class' -- diff "$G/nonfinite.exr" "$G/nonfinite.exr"
t data-loss diff-heatmap-over-input 1 'is also an input' -- diff "$G/grey.exr" "$G/nonfinite.exr" --heatmap "$G/grey.exr"
t data-loss diff-heatmap-to-device 1 'a device' -- diff "$G/grey.exr" "$G/grey.exr" --heatmap /dev/full
t unbounded diff-dev-zero 1 'not a regular file' -- diff /dev/zero "$G/grey.exr"
t unclear diff-size-mismatch 1 'is 4x4 but TEST' -- diff "$G/grey.exr" "$G/other_size.exr"
t unclear diff-missing 1 'missing.exr' -- diff "$G/missing.exr" "$G/grey.exr"
t unclear diff-not-an-image 1 'ok.isl' -- diff "$G/ok.isl" "$G/grey.exr"
t wrong-exit diff-one-input 2 'hint:' -- diff "$G/grey.exr"

# ---- conform and sweep ---------------------------------------------------------------------------------------
t data-loss conform-json-to-device 1 "--json '/dev/full'.*a device" -- conform --corpus "$G/badcorpus" --json /dev/full
t data-loss conform-two-outputs-one-file 1 'names the same file' -- conform --corpus "$G/badcorpus" --json "$W/r.json" --junit "$W/r.json"
# A full disk after the first of two outputs: the JUnit XML of three cases (< 1 KiB) is written, their JSON
# (> 1 KiB) is not,
# and the message says so.
# 2 KiB: the JUnit of three cases (about 1.2 KB with each case's oracle properties) fits, their JSON (about 4 KB)
# does not.
t data-loss conform-full-disk-says-what-was-written 1 "--json: .*(File too large|No space).*written before it, complete: --junit '$W/r.xml'" -- limit:2 conform --corpus "$G/okcorpus" --precision fp32 --junit "$W/r.xml" --json "$W/r.json"
c "the JUnit file written before the failure is whole" grep -q '</testsuites>' "$W/r.xml"
c "no JSON file after the failed write" test ! -e "$W/r.json"
t unclear conform-missing-corpus 1 'missing' -- conform --corpus "$G/missing"
t unclear conform-bad-test-file 1 'bad.shader_test' -- conform --corpus "$G/badcorpus"
t wrong-exit conform-zero-jobs 2 'hint:' -- conform --corpus "$G/badcorpus" -j 0
t data-loss sweep-output-is-file 1 "-o '$G/previous.json': exists and is not a folder" -- sweep --from "$G/bad_results.json" -o "$G/previous.json"
t unbounded sweep-from-dev-zero 1 'not a regular file' -- sweep --from /dev/zero -o "$W/report"
t unclear sweep-from-not-results 1 'not the JSON of mpshade conform' -- sweep --from "$G/bad_results.json" -o "$W/report"
t unclear sweep-from-missing 1 'missing.json' -- sweep --from "$G/missing.json" -o "$W/report"

# ---- everything else -----------------------------------------------------------------------------------------
t wrong-exit info-bad-limit 2 'hint:' -- info --max-memory-mb many
t wrong-exit perf-without-subcommand 2 'hint:' -- perf
t wrong-exit unknown-subcommand 2 'hint:' -- frobnicate
t wrong-exit no-subcommand 2 'hint:' --

echo "hostile shard $shard/$shards: $passed passed, $failed failed (of $number cases in the suite)"
if ((failed > 0)); then
  printf '%s' "$failures"
  exit 1
fi
