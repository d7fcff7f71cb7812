#!/usr/bin/env node
// Decodes a .mwv stream with the WebAssembly decoder under node, pushing it in
// chunks as a download would arrive, and prints the summary line of
// `meshwave decode` (or, with --json, the counts and the FNV-1a 64 hashes of
// the positions and triangles that `meshwave decode --json` prints).
//
//   node bindings/web/decode.mjs IN.mwv [--original-connectivity] [--lod J]
//        [--temporal-level K] [--chunk BYTES] [--json]
//
// The module is looked for in $MESHWAVE_WEB_DIR, else build-web/web beside
// this repository's root (bindings/web/build.sh writes it there).
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

function usage(message) {
  if (message) console.error(`decode.mjs: ${message}`);
  console.error('usage: node decode.mjs IN.mwv [--original-connectivity] [--lod J] [--temporal-level K] [--chunk BYTES] [--json]');
  process.exit(2);
}

function parseArgs(argv) {
  const o = { input: null, originalConnectivity: false, lod: -1, temporalLevel: 0, chunk: 65536, json: false };
  const int = (name, v, min) => {
    if (v === undefined || !/^-?\d+$/.test(v) || Number(v) < min) usage(`${name} needs an integer >= ${min}`);
    return Number(v);
  };
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    if (a === '--original-connectivity') o.originalConnectivity = true;
    else if (a === '--lod') o.lod = int(a, argv[++i], -1);
    else if (a === '--temporal-level') o.temporalLevel = int(a, argv[++i], 0);
    else if (a === '--chunk') o.chunk = int(a, argv[++i], 1);
    else if (a === '--json') o.json = true;
    else if (a.startsWith('-')) usage(`unknown option ${a}`);
    else if (o.input) usage('one input only');
    else o.input = a;
  }
  if (!o.input) usage('no input');
  return o;
}

const here = path.dirname(fileURLToPath(import.meta.url));
const webDir = process.env.MESHWAVE_WEB_DIR || path.join(here, '..', '..', 'build-web', 'web');
let api;
try {
  api = await import(pathToFileURL(path.join(webDir, 'meshwave.mjs')).href);
} catch (e) {
  console.error(`decode.mjs: no WebAssembly decoder in ${webDir} (build it with bash bindings/web/build.sh, or set MESHWAVE_WEB_DIR): ${e.message}`);
  process.exit(2);
}

const o = parseArgs(process.argv.slice(2));
let bytes;
try {
  bytes = await readFile(o.input);
} catch (e) {
  console.error(`decode.mjs: ${o.input}: ${e.message}`);
  process.exit(2);
}

const mw = await api.loadMeshwave();
const decoder = mw.createStreamDecoder({ originalConnectivity: o.originalConnectivity, lod: o.lod, temporalLevel: o.temporalLevel });
let frames = 0;
let first = null, last = null;
let positions = undefined;
const start = process.hrtime.bigint();
try {
  for (let at = 0; at < bytes.length; at += o.chunk) {
    decoder.push(bytes.subarray(at, Math.min(bytes.length, at + o.chunk)), (frame, view) => {
      const b = api.bytesOf(view);
      positions = api.fnv1a64(b, positions);
      const h = api.fnvHex(api.fnv1a64(b));
      if (first === null) first = h;
      last = h;
      ++frames;
    });
  }
  decoder.finish();
} catch (e) {
  console.error(`decode.mjs: ${o.input}: ${e.message}`);
  process.exit(e.code === api.Status.NEEDS_MORE_DATA ? 1 : 2);
}
const seconds = Number(process.hrtime.bigint() - start) / 1e9;
const vertices = decoder.vertexCount;
const triangles = decoder.triangles;
const faces = decoder.faces;
const attributes = decoder.attributes.map((a) => ({
  name: a.name, components: a.components, values_fnv1a64: api.fnvHex(api.fnv1a64(api.bytesOf(a.values))),
}));
const texture = decoder.texture;
const parts = decoder.parts, materials = decoder.materials;
decoder.destroy();
if (o.json) {
  console.log(JSON.stringify({
    input: o.input,
    frames,
    vertices,
    triangles: triangles.length / 3,
    bytes: bytes.length,
    seconds,
    positions_fnv1a64: api.fnvHex(positions ?? { hi: 0xcbf29ce4, lo: 0x84222325 }),
    triangles_fnv1a64: api.fnvHex(api.fnv1a64(api.bytesOf(triangles))),
    faces: faces.length ? faces.length : triangles.length / 3,
    faces_fnv1a64: api.fnvHex(api.fnv1a64(api.bytesOf(faces))),
    first_frame_fnv1a64: first,
    last_frame_fnv1a64: last,
    vertex_frames_per_second: (frames * vertices) / seconds,
    attributes,
    texture_bytes: texture ? texture.bytes.length : 0,
    parts,
    materials,
  }, null, 2));
} else {
  console.log(`${frames} frames of ${vertices} vertices in ${seconds.toFixed(3)} s (${bytes.length} bytes pushed in chunks of ${o.chunk})`);
}
