#!/usr/bin/env bash
# Regenerates the conformance vectors with the reference encoder and decoder.
# Usage: format-spec/conformance/make.sh MESHWAVE   (run it only when the format changes)
set -euo pipefail
mw="$1"
here="$(cd "$(dirname "$0")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
rm -f "$here"/valid/*.mwv "$here"/invalid/*.mwv
mkdir -p "$here/valid" "$here/invalid"
"$mw" generate "$work/torus.pc2" --frames 12 --major 24 --minor 8 > /dev/null
enc() { "$mw" encode "$work/torus.pc2" -o "$here/valid/$1.mwv" "${@:2}" > /dev/null; }
enc mode1 --mode i --rate 6 --gop 4
enc mode2 --mode ii --rate 6 --gop 4 --levels 1
enc mode3 --mode iii --rate 6 --gop 8 --levels 2 --temporal-filter 53 --spatial-filter butterfly
enc mode3-haar-loop-lowband --mode iii --rate 6 --gop 4 --levels 1 --temporal-filter haar --spatial-filter loop --no-spatial-high-bands
enc mode3-no-orig --mode iii --rate 4 --gop 12 --levels 2 --no-original-connectivity
enc mode4 --mode iv --rate 6 --gop 4 --vertex-base 24
enc mode4-flat --mode iv --rate 6 --gop 4
# ORIG with an unweld table whose vertex map is the identity: the torus's triangle order alone (4.1).
enc mode4-keep-order --mode iv --rate 12 --gop 4 --vertex-base 24 --keep-triangle-order
enc mode4-local-53 --mode iv --rate 6 --gop 8 --temporal-filter 53 --vertex-local-frames --vertex-blocks 2 --vertex-base 32
# HEAD.period (6): the torus's first 6 frames twice, found by the encoder (period 6) in
# mode 4, and given in mode 1 with a GOP that ends inside the second cycle.
/usr/bin/python3 - "$work/torus.pc2" "$work/loop.pc2" <<'PY'
import struct, sys
b = open(sys.argv[1], "rb").read()
n = struct.unpack_from("<i", b, 16)[0]
head = bytearray(b[:32]); struct.pack_into("<i", head, 28, 12)
cycle = b[32:32 + 6 * n * 12]
open(sys.argv[2], "wb").write(bytes(head) + cycle + cycle)
PY
cp "$work/torus.obj" "$work/loop.obj"
"$mw" encode "$work/loop.pc2" -o "$here/valid/mode4-period.mwv" --mode iv --rate 3 --gop 12 --vertex-base 24 > /dev/null
"$mw" encode "$work/loop.pc2" -o "$here/valid/mode1-period.mwv" --mode i --rate 3 --gop 8 --period 6 > /dev/null
# Isolated vertices (3): the torus with a loose vertex first and two last, each
# following a torus vertex at an offset; BASE's Draco mesh (mode 4) and ORIG's
# (mode 3) have fewer points than the declared vertex count.
/usr/bin/python3 - "$work/torus.pc2" "$work/torus.obj" "$work/loose.pc2" "$work/loose.obj" <<'PY'
import struct, sys
b = open(sys.argv[1], "rb").read()
n, frames = struct.unpack_from("<i", b, 16)[0], struct.unpack_from("<i", b, 28)[0]
head = bytearray(b[:32]); struct.pack_into("<i", head, 16, n + 3)
out = bytearray(head)
for f in range(frames):
    frame = b[32 + f * n * 12:32 + (f + 1) * n * 12]
    def loose(v, dx):
        x, y, z = struct.unpack_from("<3f", frame, v * 12)
        return struct.pack("<3f", x + dx, y, z - dx)
    out += loose(0, 0.5) + frame + loose(n // 2, 0.7) + loose(n - 1, -0.6)
open(sys.argv[3], "wb").write(bytes(out))
lines = open(sys.argv[2]).read().splitlines()
verts = [l for l in lines if l.startswith("v ")]
faces = ["f " + " ".join(str(int(x) + 1) for x in l.split()[1:]) for l in lines if l.startswith("f ")]
open(sys.argv[4], "w").write("\n".join([verts[0]] + verts + verts[-2:] + faces) + "\n")
PY
"$mw" encode "$work/loose.pc2" --mesh "$work/loose.obj" -o "$here/valid/mode4-isolated.mwv" --mode iv --rate 8 --gop 4 --vertex-base 24 > /dev/null
"$mw" encode "$work/loose.pc2" --mesh "$work/loose.obj" -o "$here/valid/mode3-isolated.mwv" --mode iii --rate 12 --gop 4 --levels 1 > /dev/null
# POLY (4.9): the torus's triangle pairs (a, b, c), (a, c, d) as quads a b c d, every fifth
# quad joined with the next triangle of its fan into a pentagon where one follows.
/usr/bin/python3 - "$work/torus.obj" "$work/quads.obj" <<'PY'
import sys
lines = open(sys.argv[1]).read().splitlines()
verts = [l for l in lines if l.startswith("v ")]
tris = [[int(x) for x in l.split()[1:]] for l in lines if l.startswith("f ")]
faces, i = [], 0
while i < len(tris):
    f = list(tris[i]); i += 1
    while i < len(tris) and len(f) < (5 if len(faces) % 5 == 0 else 4) and tris[i][0] == f[0] and tris[i][1] == f[-1]:
        f.append(tris[i][2]); i += 1
    faces.append(f)
open(sys.argv[2], "w").write("\n".join(verts + ["f " + " ".join(map(str, f)) for f in faces]) + "\n")
PY
"$mw" encode "$work/torus.pc2" --mesh "$work/quads.obj" -o "$here/valid/mode4-polygons.mwv" --mode iv --rate 8 --gop 4 --vertex-base 24 > /dev/null
"$mw" encode "$work/torus.pc2" --mesh "$work/quads.obj" -o "$here/valid/mode1-polygons.mwv" --mode i --rate 8 --gop 4 > /dev/null
# ATTR (4.7): the torus as glTF with TEXCOORD_0 and COLOR_0, 12 and 0 (float32) bits.
"$mw" generate "$work/torus.glb" --frames 12 --major 24 --minor 8 --attributes > /dev/null
"$mw" encode "$work/torus.glb" -o "$here/valid/mode4-attributes.mwv" --mode iv --rate 24 --gop 4 --vertex-base 24 --attribute-bits 12 > /dev/null
"$mw" encode "$work/torus.glb" -o "$here/valid/mode1-attributes-float.mwv" --mode i --rate 32 --gop 4 --attribute-bits 0 > /dev/null
# The seamed torus in mode 3: ORIG's map and its unweld table by corners over the map's mesh.
"$mw" encode "$work/torus.glb" -o "$here/valid/mode3-seams.mwv" --mode iii --rate 24 --gop 4 --levels 1 > /dev/null
# PART (4.8): three tori, each an input part; materials red, blue and none.
"$mw" generate "$work/parts.glb" --frames 12 --major 24 --minor 8 --parts 3 > /dev/null
"$mw" encode "$work/parts.glb" -o "$here/valid/mode4-parts.mwv" --mode iv --rate 8 --gop 4 --vertex-base 24 > /dev/null
# The smallest mesh, a lone triangle that moves (3): its vertex order is all
# predicted, so BASE (flags 3) ends with an empty vertex-order segment.
/usr/bin/python3 - "$work/lone.pc2" "$work/lone.obj" <<'PY'
import math, struct, sys
out = bytearray(struct.pack("<12siiffi", b"POINTCACHE2\0", 1, 3, 0.0, 1.0, 8))
for f in range(8):
    for v, (x, y) in enumerate([(0, 0), (1, 0), (0, 1)]):
        out += struct.pack("<3f", x + 0.1 * math.sin(0.5 * f + v), y + 0.05 * f, 0.1 * math.cos(0.3 * f * v))
open(sys.argv[1], "wb").write(bytes(out))
open(sys.argv[2], "w").write("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
PY
"$mw" encode "$work/lone.pc2" --mesh "$work/lone.obj" -o "$here/valid/mode4-lone-triangle.mwv" --mode iv --rate 200 --gop 4 > /dev/null
# Units (6, "normalized"): the torus scaled by 2^40, whose fan normals' squared lengths overflow
# binary32, and by 2^-40, whose underflow: their frames come from the scaled normal.
for e in 40 -40; do
  /usr/bin/python3 - "$work/torus.pc2" "$work/scaled$e.pc2" "$e" <<'PY'
import math, struct, sys
b = open(sys.argv[1], "rb").read()
n, frames = struct.unpack_from("<i", b, 16)[0], struct.unpack_from("<i", b, 28)[0]
k = math.ldexp(1.0, int(sys.argv[3]))
values = struct.unpack_from("<%df" % (n * frames * 3), b, 32)
open(sys.argv[2], "wb").write(b[:32] + struct.pack("<%df" % len(values), *[v * k for v in values]))
PY
  cp "$work/torus.obj" "$work/scaled$e.obj"
done
"$mw" encode "$work/scaled40.pc2" -o "$here/valid/mode4-scale-up.mwv" --mode iv --rate 6 --gop 4 --vertex-base 24 > /dev/null
"$mw" encode "$work/scaled-40.pc2" -o "$here/valid/mode4-scale-down.mwv" --mode iv --rate 6 --gop 4 --vertex-base 24 > /dev/null
# name, stream, decode options (space-separated, "-" for none)
{
  echo -e "mode1-original\tmode1\t--original-connectivity"
  echo -e "mode1\tmode1\t-"
  echo -e "mode2-original\tmode2\t--original-connectivity"
  echo -e "mode3\tmode3\t-"
  echo -e "mode3-original\tmode3\t--original-connectivity"
  echo -e "mode3-lod1\tmode3\t--lod 1"
  echo -e "mode3-temporal1\tmode3\t--temporal-level 1"
  echo -e "mode3-frames\tmode3\t--frames 8:12"
  echo -e "mode3-prefix\tmode3\t--bytes 2000"
  echo -e "mode3-haar-loop-lowband\tmode3-haar-loop-lowband\t-"
  echo -e "mode3-no-orig\tmode3-no-orig\t-"
  echo -e "mode4\tmode4\t-"
  echo -e "mode4-original\tmode4\t--original-connectivity"
  echo -e "mode4-original-lod1\tmode4\t--original-connectivity --lod 1"
  echo -e "mode4-temporal1\tmode4\t--original-connectivity --temporal-level 1"
  echo -e "mode4-prefix\tmode4\t--original-connectivity --bytes 1200"
  echo -e "mode4-flat-original\tmode4-flat\t--original-connectivity"
  echo -e "mode4-local-53\tmode4-local-53\t--original-connectivity"
  echo -e "mode4-local-53-lod2\tmode4-local-53\t--lod 2"
  echo -e "mode4-attributes\tmode4-attributes\t--original-connectivity"
  echo -e "mode1-attributes-float\tmode1-attributes-float\t--original-connectivity"
  echo -e "mode3-seams\tmode3-seams\t--original-connectivity"
  echo -e "mode4-period\tmode4-period\t--original-connectivity"
  echo -e "mode4-period-temporal1\tmode4-period\t--original-connectivity --temporal-level 1"
  echo -e "mode4-period-frames\tmode4-period\t--original-connectivity --frames 5:9"
  echo -e "mode1-period\tmode1-period\t--original-connectivity"
  echo -e "mode4-parts\tmode4-parts\t--original-connectivity"
  echo -e "mode4-parts-hierarchy\tmode4-parts\t-"
  echo -e "mode4-isolated-original\tmode4-isolated\t--original-connectivity"
  echo -e "mode4-isolated\tmode4-isolated\t-"
  echo -e "mode3-isolated-original\tmode3-isolated\t--original-connectivity"
  echo -e "mode4-polygons-original\tmode4-polygons\t--original-connectivity"
  echo -e "mode4-polygons-lod1\tmode4-polygons\t--original-connectivity --lod 1"
  echo -e "mode1-polygons-original\tmode1-polygons\t--original-connectivity"
  echo -e "mode4-keep-order-original\tmode4-keep-order\t--original-connectivity"
  echo -e "mode4-scale-up-original\tmode4-scale-up\t--original-connectivity"
  echo -e "mode4-scale-down-original\tmode4-scale-down\t--original-connectivity"
  echo -e "mode4-lone-triangle-original\tmode4-lone-triangle\t--original-connectivity"
} > "$work/cases.tsv"
{
  echo -e "# name\tstream\toptions\tframes\tvertices\ttriangles\tpositions_fnv1a64\ttriangles_fnv1a64\tattributes_fnv1a64\tfaces_fnv1a64"
  while IFS=$'\t' read -r name stream opts; do
    o=(); [ "$opts" != "-" ] && read -r -a o <<< "$opts"
    j=$("$mw" decode "$here/valid/$stream.mwv" "${o[@]}" --json)
    /usr/bin/python3 -c 'import json,sys; j=json.loads(sys.argv[1]); print("\t".join([sys.argv[2], sys.argv[3], sys.argv[4], str(j["frames"]), str(j["vertices"]), str(j["triangles"]), j["positions_fnv1a64"], j["triangles_fnv1a64"], j["attributes_fnv1a64"], j["faces_fnv1a64"]]))' "$j" "$name" "$stream" "$opts"
  done < "$work/cases.tsv"
} > "$here/valid.tsv"
# Must-fail streams, made from mode3.mwv, with the error text a decoder reports.
/usr/bin/python3 - "$here" <<'PY'
import struct, sys, zlib
here = sys.argv[1]
src = open(f"{here}/valid/mode3.mwv", "rb").read()
def crc32c(data, crc=0):
    crc ^= 0xFFFFFFFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = (crc >> 1) ^ 0x82F63B78 if crc & 1 else crc >> 1
    return crc ^ 0xFFFFFFFF
def chunks(b):
    out, pos = [], 12
    while pos + 12 <= len(b):
        n = struct.unpack_from("<I", b, pos + 4)[0]
        out.append((pos, b[pos:pos + 4], n))
        pos += 12 + n
    return out
def repair(b):
    b = bytearray(b)
    for pos, t, n in chunks(b):
        struct.pack_into("<I", b, pos + 8 + n, crc32c(bytes(b[pos:pos + 4]) + bytes(b[pos + 8:pos + 8 + n])))
    return bytes(b)
cs = chunks(src)
cases = []
b = bytearray(src); b[1] = ord("X"); cases.append(("bad-magic", b, "bad magic"))
b = bytearray(src); b[8] = 1; cases.append(("bad-version", b, "version"))
b = bytearray(src); b[10] = 1; cases.append(("reserved-flags", b, "reserved bits"))
b = bytearray(src); b[cs[2][0] + 20] ^= 1; cases.append(("bad-crc", b, "CRC-32C mismatch"))
cases.append(("trailing-byte", src + b"\0", "after END_"))
b = bytearray(src); b[cs[0][0] + 8] = 7; cases.append(("bad-mode", repair(b), "HEAD.mode"))
b = bytearray(src); struct.pack_into("<I", b, cs[1][0] + 8, 0xFFFFFFF0); cases.append(("forged-base-count", repair(b), "BASE.vertex_count"))
toc = [c for c in cs if c[1] == b"TOC_"][0]
b = bytearray(src); b[toc[0] + 9] ^= 1; cases.append(("toc-mismatch", repair(b), "TOC_"))
# The last GOP_'s length hit so that it runs past the end: TOC_ disagrees, so corrupt, not cut (4.5).
b = bytearray(src); b[[c for c in cs if c[1] == b"GOP_"][-1][0] + 6] ^= 0x10
cases.append(("gop-length-past-end", b, "does not match the GOP_ chunk"))
cases.append(("head-only", src[:cs[1][0]], "BASE"))
b = bytearray(src); b[cs[0][0] + 8 + 6] = 9; cases.append(("bad-level-split", repair(b), "HEAD.level_split"))
# Edits of the first GOP's payload, with its length and TOC_ entry fixed.
def varint(v):
    out = bytearray()
    while True:
        x = v & 0x7F; v >>= 7
        out.append(x | (0x80 if v else 0))
        if not v: return bytes(out)
def read_varint(b, pos):
    v, shift = 0, 0
    while True:
        v |= (b[pos] & 0x7F) << shift; shift += 7; pos += 1
        if not b[pos - 1] & 0x80: return v, pos
gop = [c for c in cs if c[1] == b"GOP_"][0]
payload = src[gop[0] + 8:gop[0] + 8 + gop[2]]
def with_gop(new_payload):
    b = bytearray(src)
    b[gop[0] + 8:gop[0] + 8 + gop[2]] = new_payload
    struct.pack_into("<I", b, gop[0] + 4, len(new_payload))
    old, new = varint(12 + gop[2]), varint(12 + len(new_payload))
    assert len(old) == len(new) and b[toc[0] + 9:toc[0] + 9 + len(old)] == old  # fewer than 128 GOPs
    b[toc[0] + 9:toc[0] + 9 + len(old)] = new
    return repair(b)
_, p1 = read_varint(payload, 0)
_, p2 = read_varint(payload, p1)
_, p3 = read_varint(payload, p2)
cases.append(("forged-table-size", with_gop(payload[:p2] + varint(len(payload) + 100) + payload[p3:]), "GOP_.table_size"))
cases.append(("gop-extra-byte", with_gop(payload + b"\0"), "the segments take"))
# Mode 4: a hierarchy deeper than the connectivity allows (HEAD rewritten with
# its weights), and BASE without the vertex indices mode 4 needs.
src4 = open(f"{here}/valid/mode4.mwv", "rb").read()
cs4 = chunks(src4)
hpos, _, hlen = cs4[0]
head = bytearray(src4[hpos + 8:hpos + 8 + hlen])
tl, sl = head[4], head[5]
head[5] = 31
head += struct.pack("<f", 1.0) * (2 * (tl + 1) * (31 + 1) - 2 * (tl + 1) * (sl + 1))
b = bytearray(src4[:hpos]) + b"HEAD" + struct.pack("<I", len(head)) + head + b"\0\0\0\0" + src4[hpos + 12 + hlen:]
cases.append(("mode4-too-many-levels", repair(b), "HEAD.spatial_levels"))
b = bytearray(src4); b[cs4[1][0] + 16] = 0; cases.append(("mode4-base-without-indices", repair(b), "mode 4 needs vertex indices"))
# BASE.vertex_count one below the Draco mesh's points (fewer points are isolated vertices, 3; more are not).
b = bytearray(src4); struct.pack_into("<I", b, cs4[1][0] + 8, struct.unpack_from("<I", b, cs4[1][0] + 8)[0] - 1)
cases.append(("base-count-below-draco", repair(b), "Draco's at most"))
b = bytearray(src); struct.pack_into("<I", b, cs[1][0] + 8, struct.unpack_from("<I", b, cs[1][0] + 8)[0] + 1)
cases.append(("mode3-base-isolated", repair(b), "only modes 1 and 4"))
# BASE's vertex-order stream (3): bit 1 without bit 0, and bytes that are no permutation.
b = bytearray(src4); b[cs4[1][0] + 16] = 2; cases.append(("base-order-without-indices", repair(b), "without vertex indices"))
bpos, _, blen = cs4[1]
draco_size = struct.unpack_from("<I", src4, bpos + 8 + 9)[0]
order_at = bpos + 8 + 13 + draco_size
b = bytearray(src4); b[order_at:bpos + 8 + blen] = b"\xff" * (bpos + 8 + blen - order_at)
cases.append(("base-order-garbage", repair(b), "BASE.vertex_order"))
# POLY (4.9), read with the original connectivity: one polygon fewer than the faces give, none at all.
srcy = open(f"{here}/valid/mode4-polygons.mwv", "rb").read()
ypos = [c for c in chunks(srcy) if c[1] == b"POLY"][0][0]
b = bytearray(srcy); struct.pack_into("<I", b, ypos + 8, struct.unpack_from("<I", b, ypos + 8)[0] - 1)
cases.append(("poly-count", repair(b), "POLY.faces", "--original-connectivity"))
b = bytearray(srcy); struct.pack_into("<I", b, ypos + 8, 0)
cases.append(("poly-count-zero", repair(b), "POLY.polygon_count", "--original-connectivity"))
# ATTR (4.7), read with the original connectivity: a forged component count,
# a name that is not a glTF semantic, a byte after the last field, ATTR after TOC_.
srca = open(f"{here}/valid/mode4-attributes.mwv", "rb").read()
csa = chunks(srca)
apos, _, alen = [c for c in csa if c[1] == b"ATTR"][0]
name_len = srca[apos + 9]
b = bytearray(srca); b[apos + 10 + name_len] = 1
cases.append(("attr-components", repair(b), "ATTR.attribute[0].draco", "--original-connectivity"))
b = bytearray(srca); b[apos + 10] = ord("t")
cases.append(("attr-bad-name", repair(b), "ATTR.attribute[0].name", "--original-connectivity"))
attr = srca[apos:apos + 12 + alen]
grown = b"ATTR" + struct.pack("<I", alen + 1) + srca[apos + 8:apos + 8 + alen] + b"\0" + b"\0\0\0\0"
b = srca[:apos] + grown + srca[apos + 12 + alen:]
cases.append(("attr-trailing-byte", repair(b), "after the last field", "--original-connectivity"))
tpos, _, tlen = [c for c in csa if c[1] == b"TOC_"][0]
toc_chunk = srca[tpos:tpos + 12 + tlen]
b = srca[:apos] + toc_chunk + attr + srca[tpos + 12 + tlen:]
cases.append(("attr-after-toc", b, "out of place", "--original-connectivity"))
# ORIG's unweld table by corners (bit 2) without the table (bit 1): the textured torus has seams.
opos = [c for c in csa if c[1] == b"ORIG"][0][0]
b = bytearray(srca); b[opos + 8] = 4
cases.append(("orig-corners-without-unweld", repair(b), "without an unweld table", "--original-connectivity"))
# HEAD.period (2, after the 53 bytes up to reconstruction_offset) equal to gop_size.
srcp = open(f"{here}/valid/mode4-period.mwv", "rb").read()
ppos = chunks(srcp)[0][0]
assert srcp[ppos + 8 + 3] & 8
b = bytearray(srcp); struct.pack_into("<H", b, ppos + 8 + 53, struct.unpack_from("<H", b, ppos + 8 + 7)[0])
cases.append(("head-period-gop", repair(b), "HEAD.period"))
# PART (4.8), read with the original connectivity: parts that leave the last
# vertex out, a material index past the materials, PART after TOC_.
srcq = open(f"{here}/valid/mode4-parts.mwv", "rb").read()
csq = chunks(srcq)
qpos, _, qlen = [c for c in csq if c[1] == b"PART"][0]
q = srcq[qpos + 8:qpos + 8 + qlen]
materials, at = read_varint(q, 0)
for _ in range(materials): at += 1 + q[at] + 42
mat_end = at
count, at = read_varint(q, at)
parts = []
for _ in range(count):
    name = q[at:at + 1 + q[at]]; at += len(name)
    n, at = read_varint(q, at)
    m, at = read_varint(q, at)
    parts.append((name, n, m))
def with_parts(ps):
    body = q[:mat_end] + varint(len(ps)) + b"".join(nm + varint(n) + varint(m) for nm, n, m in ps)
    return repair(srcq[:qpos] + b"PART" + struct.pack("<I", len(body)) + body + b"\0\0\0\0" + srcq[qpos + 12 + qlen:])
cases.append(("part-short", with_parts(parts[:-1] + [(parts[-1][0], parts[-1][1] - 1, parts[-1][2])]), "the parts hold",
              "--original-connectivity"))
cases.append(("part-material", with_parts([(parts[0][0], parts[0][1], materials + 1)] + parts[1:]), "PART.part[0].material",
              "--original-connectivity"))
ttpos, _, ttlen = [c for c in csq if c[1] == b"TOC_"][0]
b = srcq[:qpos] + srcq[ttpos:ttpos + 12 + ttlen] + srcq[qpos:qpos + 12 + qlen] + srcq[ttpos + 12 + ttlen:]
cases.append(("part-after-toc", b, "out of place", "--original-connectivity"))
with open(f"{here}/invalid.tsv", "w") as f:
    f.write("# name\texpected error text\tdecode options (optional)\n")
    for name, data, text, *opts in cases:
        open(f"{here}/invalid/{name}.mwv", "wb").write(bytes(data))
        f.write(f"{name}\t{text}" + (f"\t{opts[0]}" if opts else "") + "\n")
PY
# A segment of a segment-parallel encode (SEGM, 4.6): not a stream.
"$mw" encode "$work/torus.pc2" -o "$here/invalid/segment.mwv" --mode iv --quality 70 --gop 4 --frames 4:8 > /dev/null
echo -e "segment\tjoin the segments with meshwave concat" >> "$here/invalid.tsv"
echo "vectors written to $here"
