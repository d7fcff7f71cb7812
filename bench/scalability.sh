#!/usr/bin/env bash
# Scalable decoding on samba: bytes read per temporal level, LOD and frame range,
# and KG error as the byte prefix grows (one 64-frame GOP). Markdown on stdout.
# Usage: bench/scalability.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
mw="$build/codec/meshwave"
data="${MESHWAVE_DATA_DIR:-../shared/data}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
field() { /usr/bin/python3 -c 'import json,sys; print(json.loads(sys.argv[1])[sys.argv[2]])' "$1" "$2"; }
# Bytes read by each scalable decode of SEQ encoded at RATE bpvf (default settings: one
# zerotree block per level, so every LOD reads only its levels).
table() {
  seq="$1" rate="$2"
  "$mw" encode "$data/$seq.pc2" -o "$work/$seq.mwv" --rate "$rate" --mode iii > /dev/null
  size=$(stat -c %s "$work/$seq.mwv")
  echo
  echo "$seq at $rate bpvf, mode iii 3D (GOP 64): $size bytes"
  echo
  echo "| decode | frames | vertices | bytes read | share | decode s (2 threads) |"
  echo "|---|---|---|---|---|---|"
  row() {
    j=$("$mw" decode "$work/$seq.mwv" "$@" --json)
    r=$(field "$j" bytes_read)
    echo "| ${*:-full} | $(field "$j" frames) | $(field "$j" vertices) | $r | $(/usr/bin/python3 -c "print(f'{$r / $size:.1%}')") | $(/usr/bin/python3 -c "print(f'{$(field "$j" seconds):.3f}')") |"
  }
  row
  for k in 1 2 3; do row --temporal-level "$k"; done
  levels=$(/usr/bin/python3 -c 'import json,sys; print(json.loads(sys.argv[1])["levels"])' "$("$mw" decode "$work/$seq.mwv" --frames 0:1 --json)")
  for ((l = 0; l < levels; ++l)); do row --lod "$l"; done
  row --lod 1 --temporal-level 2
  frames=$(field "$("$mw" decode "$work/$seq.mwv" --lod 0 --json)" frames)
  row --frames 0:$((frames < 64 ? frames / 2 : 64))
  row --frames $((frames / 2)):$((frames / 2 + 10))
}
table samba 2
table horse-gallop 8
# Prefix of one GOP: the first 64 frames as their own sequence.
/usr/bin/python3 - "$data/samba.pc2" "$work/samba64.pc2" <<'PY'
import struct, sys
d = open(sys.argv[1], "rb").read()
n = struct.unpack_from("<i", d, 16)[0]
hdr = bytearray(d[:32]); struct.pack_into("<i", hdr, 28, 64)
open(sys.argv[2], "wb").write(bytes(hdr) + d[32:32 + 64 * n * 12])
PY
cp "$data/samba.obj" "$work/samba64.obj"
"$mw" encode "$work/samba64.pc2" -o "$work/gop.mwv" --rate 2 --mode iii > /dev/null
gsize=$(stat -c %s "$work/gop.mwv")
echo
echo "One GOP (samba frames 0-63, $gsize bytes at 2 bpvf): KG error of a byte prefix, original connectivity"
echo
echo "| prefix bytes | share | KG % | RMS % diag |"
echo "|---|---|---|---|"
for share in 0.35 0.45 0.6 0.8 1.0; do
  n=$(/usr/bin/python3 -c "print(int($gsize * $share))")
  "$mw" decode "$work/gop.mwv" --bytes "$n" --original-connectivity -o "$work/p.pc2" > /dev/null
  e=$("$mw" eval "$work/samba64.pc2" "$work/p.pc2" --frame-step 8 --json)
  echo "| $n | $share | $(/usr/bin/python3 -c "print(f'{$(field "$e" kg_percent):.4f}')") | $(/usr/bin/python3 -c "print(f'{$(field "$e" rms_percent_diag):.5f}')") |"
done
