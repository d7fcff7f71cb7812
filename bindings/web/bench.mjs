#!/usr/bin/env node
// Decode speed of the WebAssembly decoder under node, against draco3d's
// WebAssembly decoder (npm) on the same frames and against the native decoder.
//
//   node bindings/web/bench.mjs --cli build-bench/codec/meshwave --data ../shared/data
//        [--speed build-bench/bench/meshwave_decode_speed] [--web build-web/web]
//        [--rate 2] [--repeat 3] > bench/RESULTS-web.md
//
// For each shared sequence: the default encoder at --rate (the stream), decoded
// on the input's connectivity by
//   - meshwave native (bench/decode_speed.cpp: one thread, frames handed to a
//     callback that keeps nothing),
//   - meshwave WebAssembly (the whole stream pushed at once, frames handed to a
//     callback that keeps nothing),
//   - draco3d: every decoded frame encoded beforehand with draco3d's encoder
//     (edgebreaker, 12-bit positions, speed 0, as bench/rd.cpp's Draco peer),
//     then each frame decoded and its positions copied out, as three.js's
//     DRACOLoader does.
// Best of --repeat runs; vertex-frames per second.
import { execFileSync } from 'node:child_process';
import { mkdirSync, readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '..', '..');
const args = process.argv.slice(2);
const opt = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 && i + 1 < args.length ? args[i + 1] : fallback;
};
const cli = path.resolve(opt('--cli', path.join(root, 'build-bench', 'codec', 'meshwave')));
const speed = path.resolve(opt('--speed', path.join(path.dirname(path.dirname(cli)), 'bench', 'meshwave_decode_speed')));
const data = path.resolve(opt('--data', path.join(root, '..', 'shared', 'data')));
const web = path.resolve(opt('--web', path.join(root, 'build-web', 'web')));
const rate = opt('--rate', '2');
const repeat = Number(opt('--repeat', '3'));
const work = path.join(path.dirname(web), 'web-bench');
mkdirSync(work, { recursive: true });

const api = await import(pathToFileURL(path.join(web, 'meshwave.mjs')).href);
const mw = await api.loadMeshwave();
const require = createRequire(path.join(here, 'package.json'));
const draco3d = require('draco3d');
const encoderModule = await draco3d.createEncoderModule({});
const decoderModule = await draco3d.createDecoderModule({});

const best = (fn) => {
  let t = Infinity;
  for (let i = 0; i < repeat; ++i) {
    const s = process.hrtime.bigint();
    fn();
    t = Math.min(t, Number(process.hrtime.bigint() - s) / 1e9);
  }
  return t;
};

function dracoFrames(frames, triangles, vertices) {
  const out = [];
  for (const positions of frames) {
    const mesh = new encoderModule.Mesh();
    const builder = new encoderModule.MeshBuilder();
    builder.AddFacesToMesh(mesh, triangles.length / 3, triangles);
    builder.AddFloatAttributeToMesh(mesh, encoderModule.POSITION, vertices, 3, positions);
    const encoder = new encoderModule.Encoder();
    encoder.SetAttributeQuantization(encoderModule.POSITION, 12);
    encoder.SetEncodingMethod(encoderModule.MESH_EDGEBREAKER_ENCODING);
    encoder.SetSpeedOptions(0, 0);
    const array = new encoderModule.DracoInt8Array();
    const n = encoder.EncodeMeshToDracoBuffer(mesh, array);
    const bytes = new Int8Array(n);
    for (let i = 0; i < n; ++i) bytes[i] = array.GetValue(i);
    out.push(bytes);
    encoderModule.destroy(array);
    encoderModule.destroy(encoder);
    encoderModule.destroy(builder);
    encoderModule.destroy(mesh);
  }
  return out;
}

function dracoDecodeAll(files, vertices) {
  const m = decoderModule;
  const decoder = new m.Decoder();
  const bytes = vertices * 12;
  const ptr = m._malloc(bytes);
  const positions = new Float32Array(vertices * 3);
  for (const f of files) {
    const mesh = new m.Mesh();
    const status = decoder.DecodeArrayToMesh(f, f.length, mesh);
    if (!status.ok()) throw new Error(`draco3d: ${status.error_msg()}`);
    const attr = decoder.GetAttribute(mesh, decoder.GetAttributeId(mesh, m.POSITION));
    decoder.GetAttributeDataArrayForAllPoints(mesh, attr, m.DT_FLOAT32, bytes, ptr);
    positions.set(new Float32Array(m.HEAPF32.buffer, ptr, vertices * 3));
    m.destroy(mesh);
  }
  m._free(ptr);
  m.destroy(decoder);
}

const sequences = ['horse-gallop', 'samba', 'pcow', 'chickenCrossing'];
const rows = [];
for (const seq of sequences) {
  const stream = path.join(work, `${seq}.mwv`);
  execFileSync(cli, ['encode', path.join(data, `${seq}.pc2`), '-o', stream, '--rate', rate], { stdio: 'ignore' });
  const bytes = readFileSync(stream);
  const nativeSeconds = JSON.parse(execFileSync(speed, [stream, '--original-connectivity', '--repeat', String(repeat)],
    { encoding: 'utf8' })).seconds;
  const decoded = mw.decode(bytes, { originalConnectivity: true });
  const frames = decoded.frames.map((f) => f.positions);
  const vertices = decoded.vertexCount;
  const vf = frames.length * vertices;
  const wasmSeconds = best(() => {
    const d = mw.createStreamDecoder({ originalConnectivity: true });
    d.push(bytes, () => {});
    d.finish();
    d.destroy();
  });
  const files = dracoFrames(frames, decoded.triangles, vertices);
  const dracoBytes = files.reduce((s, f) => s + f.length, 0);
  const dracoSeconds = best(() => dracoDecodeAll(files, vertices));
  rows.push({ seq, frames: frames.length, vertices, bytes: bytes.length, dracoBytes, native: vf / nativeSeconds / 1e6,
    wasm: vf / wasmSeconds / 1e6, draco: vf / dracoSeconds / 1e6 });
  process.stderr.write(`${seq}: native ${(vf / nativeSeconds / 1e6).toFixed(2)}, wasm ${(vf / wasmSeconds / 1e6).toFixed(2)}, draco3d ${(vf / dracoSeconds / 1e6).toFixed(2)} M vertex-frames/s\n`);
}

const cpu = os.cpus()[0]?.model ?? 'unknown CPU';
console.log('# WebAssembly decode speed');
console.log();
console.log(`Produced by \`bash bench/web.sh\` on ${os.cpus().length} cores of ${cpu},`);
console.log(`${(os.totalmem() / 2 ** 30).toFixed(0)} GiB, ${os.type()} ${os.release()}, node ${process.version}; WebAssembly built by \`bash bindings/web/build.sh\``);
console.log(`(Debian's Emscripten 3.1.6, Draco 1.5.5 from Debian's source package), draco3d ${require('draco3d/package.json').version} from npm.`);
console.log(`Streams: the default encoder at --rate ${rate}; decoded on the input's connectivity, one thread, best of ${repeat}.`);
console.log('draco3d decodes the same frames, each encoded beforehand with draco3d (edgebreaker, 12-bit positions, speed 0), positions copied out per frame.');
console.log();
console.log('| sequence | frames x vertices | meshwave bytes | draco3d bytes | native M vf/s | WebAssembly M vf/s | draco3d M vf/s | WebAssembly / draco3d | WebAssembly / native |');
console.log('|---|---|---|---|---|---|---|---|---|');
for (const r of rows)
  console.log(`| ${r.seq} | ${r.frames} x ${r.vertices} | ${r.bytes} | ${r.dracoBytes} | ${r.native.toFixed(2)} | ${r.wasm.toFixed(2)} | ${r.draco.toFixed(2)} | ${(r.wasm / r.draco).toFixed(2)}x | ${(r.wasm / r.native).toFixed(2)}x |`);
