#!/usr/bin/env node
// A static server for the player on 127.0.0.1: the built player (BUILD/web) at
// /, bindings/web/node_modules at /node_modules/, and with --data DIR that
// folder at /data/. --rate BYTES_PER_S sends files in 16 KiB pieces at that
// rate, to watch (or test) playback starting before the download ends.
//
//   node bindings/web/serve.mjs [--web build-web/web] [--data DIR] [--port 8080] [--rate 0]
//
// Prints "serving http://127.0.0.1:PORT/" once listening (port 0: any free port).
import { createReadStream, statSync } from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const args = process.argv.slice(2);
const opt = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 && i + 1 < args.length ? args[i + 1] : fallback;
};
const mounts = [
  ['/node_modules/', path.join(here, 'node_modules')],
  ['/data/', opt('--data', null)],
  ['/', path.resolve(opt('--web', path.join(here, '..', '..', 'build-web', 'web')))],
].filter(([, dir]) => dir);
const rate = Number(opt('--rate', '0'));
const types = {
  '.html': 'text/html; charset=utf-8', '.mjs': 'text/javascript', '.js': 'text/javascript',
  '.wasm': 'application/wasm', '.json': 'application/json', '.png': 'image/png', '.jpg': 'image/jpeg',
  '.glb': 'model/gltf-binary', '.gltf': 'model/gltf+json', '.bin': 'application/octet-stream',
  '.mwv': 'application/octet-stream',
};

function resolve(urlPath) {
  for (const [prefix, dir] of mounts) {
    if (!urlPath.startsWith(prefix)) continue;
    const rel = decodeURIComponent(urlPath.slice(prefix.length)) || 'index.html';
    const file = path.resolve(dir, rel);
    if (file !== dir && !file.startsWith(dir + path.sep)) return null;  // no way out of the mount
    return file;
  }
  return null;
}

const server = http.createServer((req, res) => {
  const file = resolve(new URL(req.url, 'http://localhost').pathname);
  let st;
  try {
    st = file && statSync(file);
  } catch {
    st = null;
  }
  if (!st || !st.isFile()) {
    res.writeHead(404, { 'content-type': 'text/plain' });
    res.end('not found\n');
    return;
  }
  res.writeHead(200, {
    'content-type': types[path.extname(file)] ?? 'application/octet-stream',
    'content-length': st.size,
    'cache-control': 'no-store',
  });
  const stream = createReadStream(file, { highWaterMark: 16384 });
  if (!rate) {
    stream.pipe(res);
    return;
  }
  stream.on('data', (piece) => {
    stream.pause();
    res.write(piece);
    setTimeout(() => stream.resume(), (piece.length / rate) * 1000);
  });
  stream.on('end', () => res.end());
});
server.listen(Number(opt('--port', '8080')), '127.0.0.1', () => {
  console.log(`serving http://127.0.0.1:${server.address().port}/`);
});
