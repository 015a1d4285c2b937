#!/usr/bin/env bash
# make_bad_kernels.sh ADVROAD DIR: a good small kernel and broken copies of it, for
# bad_input.cmake.
#   good.bin/.json       11 x 9 x 13 cells (1287 bytes), kmax 0.1; good_npy.npy/.json the same
#   truncated.bin/.json  the first 1000 cell bytes only, the sidecar intact
#   mismatch.npy/.json   a good .npy whose sidecar claims 21 d points instead of 11
#   lonely.bin           cell bytes without a sidecar
set -euo pipefail
advroad=$1 dir=$2
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir"
"$advroad" kernel --kappa-max 0.1 --grid 11,9,13 --out good.bin >/dev/null
"$advroad" kernel --kappa-max 0.1 --grid 11,9,13 --out good_npy.npy >/dev/null
head -c 1000 good.bin >truncated.bin
cp good.json truncated.json
cp good_npy.npy mismatch.npy
python3 - <<'PY'
import json
sidecar = json.load(open("good_npy.json"))
sidecar["grid"]["d"]["n"] = 21
json.dump(sidecar, open("mismatch.json", "w"), indent=2)
PY
cp good.bin lonely.bin
ls -l
