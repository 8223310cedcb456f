#!/usr/bin/env bash
# Makes the image textures the seed papers' shaders name (celtic, silk, noisebw.tx, park.env, …) into one
# folder, with oiiotool. ctest runs it once as the fixture `crosscheck.textures` (each oiiotool start loads
# OpenImageIO's ~250 libraries, ~0.4 s here: 22 checks making their own 17 textures spent ~150 s·proc on it);
# render_matches_ref.sh runs it itself when no folder is given.
# Usage: make_textures.sh FOLDER
set -uo pipefail
textures=$1
mkdir -p "$textures"
make_texture() {  # NAME PATTERN
  oiiotool --pattern "$2" 64x64 4 -d float -o "$textures/$1.exr" >/dev/null 2>&1 ||
    { echo "FAIL: oiiotool could not make texture $1"; exit 1; }
}
make_texture celtic checker:width=8:height=8:color1=0.9,0.8,0.2,1:color2=0.1,0.3,0.6,1
make_texture silk "noise:type=uniform:min=0.2:max=0.8:seed=3"
make_texture noisebw.tx "noise:type=gaussian:mean=0.5:stddev=0.15:mono=1:seed=7"
make_texture park.env fill:top=0.8,0.9,1,1:bottom=0.3,0.25,0.2,1
make_texture env fill:top=0.9,0.9,1,1:bottom=0.2,0.2,0.3,1
make_texture sun "noise:type=uniform:min=0:max=0.3:seed=5"
# bump_normalize's normal map: two normals, (0, 0, 1) and (0.6, 0, 0.4) (length 0.72, above normalize's 1/8);
# its diffuse term is 1 and 0.55 on the cells, so few pixels lie near its `lambert > 0.9` test.
make_texture bump checker:width=8:height=8:color1=0.5,0.5,1,1:color2=0.8,0.5,0.7,1
make_texture wood "noise:type=uniform:min=0.3:max=0.7:seed=17"
for name in leaves moss rock rot t1 t2 tex; do make_texture "$name" "noise:type=uniform:min=0:max=1:seed=11"; done

