#!/usr/bin/env node
// Tests of the WebAssembly decoder and the player against the native decoder.
//
//   node bindings/web/tests/run.mjs --cli build-test/codec/meshwave --data ../shared/data
//        [--web build-web/web] [--work DIR] [--browser /usr/bin/chromium]
//
// 1. decode.mjs under node gives the native decoder's counts and hashes
//    (positions of every frame, triangles, faces) on real streams: modes iv and iii,
//    the input's connectivity, coarser levels, lower frame rates; a cut stream
//    exits 1 (needs more data), a corrupt one exits 2 with the decoder's message.
// 2. The player in headless Chromium (puppeteer-core driving the system
//    browser), served from 127.0.0.1 at a limited rate: it starts playing before
//    the download ends, reports the native counts and first-frame hash, and the
//    rendered canvas is not blank (a screenshot is written to the work folder).
//    If Chromium cannot start, the test fails and says why.
import { execFileSync, spawn, spawnSync } from 'node:child_process';
import { copyFileSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '..', '..', '..');
const args = process.argv.slice(2);
const opt = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 && i + 1 < args.length ? args[i + 1] : fallback;
};
const cli = path.resolve(opt('--cli', path.join(root, 'build-test', 'codec', 'meshwave')));
const data = path.resolve(opt('--data', path.join(root, '..', 'shared', 'data')));
const web = path.resolve(opt('--web', path.join(root, 'build-web', 'web')));
const work = path.resolve(opt('--work', path.join(path.dirname(web), 'web-test')));
const browserPath = opt('--browser', '/usr/bin/chromium');
mkdirSync(work, { recursive: true });

let failures = 0;
let checks = 0;
function check(ok, what) {
  ++checks;
  if (ok) {
    console.log(`ok   ${what}`);
  } else {
    ++failures;
    console.log(`FAIL ${what}`);
  }
}

function native(stream, options) {
  const out = execFileSync(cli, ['decode', stream, ...options, '--json'], { encoding: 'utf8' });
  return JSON.parse(out);
}

function wasm(stream, options, chunk = 4096) {
  const r = spawnSync(process.execPath, [path.join(root, 'bindings', 'web', 'decode.mjs'), stream, ...options,
    '--chunk', String(chunk), '--json'], { encoding: 'utf8', env: { ...process.env, MESHWAVE_WEB_DIR: web } });
  return { status: r.status, stderr: r.stderr, json: r.status === 0 ? JSON.parse(r.stdout) : null };
}

function encode(input, output, options) {
  execFileSync(cli, ['encode', input, '-o', output, ...options], { stdio: ['ignore', 'ignore', 'inherit'] });
  return output;
}

// ---- 1. node against native ----
const horseIv = encode(path.join(data, 'horse-gallop.pc2'), path.join(work, 'horse-iv.mwv'), ['--mode', 'iv', '--rate', '2', '--gop', '16']);
const horseIii = encode(path.join(data, 'horse-gallop.pc2'), path.join(work, 'horse-iii.mwv'), ['--mode', 'iii', '--rate', '2', '--gop', '32']);
// GOP 128: the encoder finds horse's 24-frame period (a repeat band, format-spec 6).
const horsePeriod = encode(path.join(data, 'horse-gallop.pc2'), path.join(work, 'horse-period.mwv'), ['--mode', 'iv', '--rate', '2']);
const samba = encode(path.join(data, 'samba.pc2'), path.join(work, 'samba.mwv'), ['--rate', '2']);
// A textured glTF (UV seams, one JPEG): TEXCOORD_0 and the texture travel in ATTR.
const cesium = encode(path.join(data, 'gltf', 'CesiumMan.gltf'), path.join(work, 'cesium.mwv'), ['--mode', 'iv', '--rate', '4', '--texture']);
// A glTF asset of 19 primitives over 3 materials: they travel in PART (format-spec 4.8).
const robot = encode(path.join(data, 'gltf', 'RobotExpressive.glb'), path.join(work, 'robot.mwv'), ['--mode', 'iv', '--rate', '2', '--clip', 'all']);
const cases = [
  [horseIv, ['--original-connectivity']],
  [horseIv, ['--original-connectivity', '--lod', '4']],
  [horseIv, ['--original-connectivity', '--temporal-level', '1']],
  [horseIii, []],
  [horseIii, ['--lod', '2']],
  [horseIii, ['--original-connectivity']],
  [horsePeriod, ['--original-connectivity']],
  [horsePeriod, ['--original-connectivity', '--temporal-level', '1']],
  [samba, ['--original-connectivity']],
  [cesium, ['--original-connectivity']],
  [robot, ['--original-connectivity']],
  // An OBJ's quads and pentagons (POLY, format-spec 4.9): the conformance vector.
  [path.join(root, 'format-spec', 'conformance', 'valid', 'mode4-polygons.mwv'), ['--original-connectivity']],
];
for (const [stream, options] of cases) {
  const n = native(stream, options);
  const w = wasm(stream, options);
  const name = `${path.basename(stream)} ${options.join(' ') || '(semiregular)'}`;
  if (!w.json) {
    check(false, `${name}: decode.mjs failed: ${w.stderr.trim()}`);
    continue;
  }
  check(w.json.frames === n.frames && w.json.vertices === n.vertices && w.json.triangles === n.triangles,
    `${name}: ${w.json.frames} frames of ${w.json.vertices} vertices, ${w.json.triangles} triangles (native ${n.frames}, ${n.vertices}, ${n.triangles})`);
  check(w.json.positions_fnv1a64 === n.positions_fnv1a64 && w.json.triangles_fnv1a64 === n.triangles_fnv1a64,
    `${name}: positions ${w.json.positions_fnv1a64} triangles ${w.json.triangles_fnv1a64} (native ${n.positions_fnv1a64} ${n.triangles_fnv1a64})`);
  check(w.json.faces === n.faces && w.json.faces_fnv1a64 === n.faces_fnv1a64,
    `${name}: ${w.json.faces} faces, ${w.json.faces_fnv1a64} (native ${n.faces}, ${n.faces_fnv1a64})`);
  if (n.parts.length || w.json.parts.length)
    check(JSON.stringify(w.json.parts) === JSON.stringify(n.parts) && JSON.stringify(w.json.materials) === JSON.stringify(n.materials),
      `${name}: ${w.json.parts.length} parts, materials ${w.json.materials.map((m) => m.name).join(', ')} ` +
      `(native ${n.parts.length}, ${n.materials.map((m) => m.name).join(', ')}; every field compared)`);
  if (n.attributes.length || w.json.attributes.length)
    check(JSON.stringify(w.json.attributes) === JSON.stringify(n.attributes) && w.json.texture_bytes === n.texture_bytes,
      `${name}: attributes ${JSON.stringify(w.json.attributes)}, texture ${w.json.texture_bytes} bytes (native ${JSON.stringify(n.attributes)}, ${n.texture_bytes})`);
}
{
  const whole = readFileSync(horseIv);
  const cut = path.join(work, 'cut.mwv');
  writeFileSync(cut, whole.subarray(0, Math.floor(whole.length / 2)));
  const w = wasm(cut, ['--original-connectivity']);
  check(w.status === 1 && /stream cut|needs more data/.test(w.stderr), `a stream cut in half exits 1, needs more data: "${w.stderr.trim()}"`);
  const bad = Buffer.from(whole);
  bad[Math.floor(bad.length * 0.7)] ^= 0x10;
  const corrupt = path.join(work, 'corrupt.mwv');
  writeFileSync(corrupt, bad);
  const c = wasm(corrupt, ['--original-connectivity']);
  check(c.status === 2 && /CRC|corrupt/.test(c.stderr), `a flipped bit exits 2 and names the chunk: "${c.stderr.trim()}"`);
  const limited = spawnSync(process.execPath, ['--input-type=module', '-e', `
    const { loadMeshwave, Status } = await import(${JSON.stringify(path.join(web, 'meshwave.mjs'))});
    const { readFileSync } = await import('node:fs');
    const mw = await loadMeshwave();
    const d = mw.createStreamDecoder({ originalConnectivity: true, limits: { maxVertices: 1000 } });
    try { d.push(readFileSync(${JSON.stringify(horseIv)})); console.log('decoded'); }
    catch (e) { console.log(e.status + ': ' + e.message); }`], { encoding: 'utf8' });
  check(/^LIMIT: /.test(limited.stdout.trim()), `a vertex limit below the stream's raises LIMIT: "${limited.stdout.trim()}"`);
}

// ---- 2. the player in headless Chromium ----
async function browserTest() {
  let puppeteer;
  try {
    puppeteer = (await import(path.join(root, 'bindings', 'web', 'node_modules', 'puppeteer-core', 'lib', 'esm', 'puppeteer', 'puppeteer-core.js'))).default;
  } catch (e) {
    check(false, `puppeteer-core is not installed in bindings/web/node_modules (bash bindings/web/build.sh installs it): ${e.message}`);
    return;
  }
  const server = spawn(process.execPath, [path.join(root, 'bindings', 'web', 'serve.mjs'), '--web', web, '--data', work,
    '--port', '0', '--rate', '400000'], { stdio: ['ignore', 'pipe', 'inherit'] });
  const url = await new Promise((resolve, reject) => {
    server.stdout.on('data', (d) => {
      const m = /serving (http:\S+)/.exec(String(d));
      if (m) resolve(m[1]);
    });
    server.on('exit', (code) => reject(new Error(`serve.mjs exited with ${code}`)));
  });
  let browser;
  try {
    try {
      browser = await puppeteer.launch({
        executablePath: browserPath,
        headless: true,
        args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--window-size=800,600'],
      });
    } catch (e) {
      check(false, `headless Chromium (${browserPath}) did not start: ${e.message.split('\n')[0]}`);
      return;
    }
    const page = await browser.newPage();
    await page.setViewport({ width: 800, height: 600 });
    const logs = [];
    page.on('console', (m) => logs.push(m.text()));
    page.on('pageerror', (e) => logs.push(`page error: ${e.message}`));
    const n = native(samba, ['--original-connectivity']);
    const first = native(samba, ['--original-connectivity', '--frames', '0:1']);
    await page.goto(`${url}index.html?src=/data/${path.basename(samba)}`);
    await page.waitForFunction(() => window.meshwavePlayer && ['done', 'error'].includes(window.meshwavePlayer.state),
      { timeout: 120000 }).catch(() => {});
    const s = await page.evaluate(() => {
      const p = window.meshwavePlayer;
      return p ? { ...p, nonBlank: p.nonBlankPixels() } : null;
    });
    if (!s) {
      check(false, `the player did not start: ${logs.join(' | ')}`);
      return;
    }
    check(s.state === 'done', `player: stream decoded (state ${s.state}${s.error ? ', ' + s.error : ''})`);
    check(s.frames === n.frames && s.vertices === n.vertices && s.triangles === n.triangles,
      `player: ${s.frames} frames of ${s.vertices} vertices, ${s.triangles} triangles (native ${n.frames}, ${n.vertices}, ${n.triangles})`);
    check(s.firstFrameHash === first.positions_fnv1a64, `player: first frame ${s.firstFrameHash} (native ${first.positions_fnv1a64})`);
    check(s.firstFrameBytes > 0 && s.firstFrameBytes < s.totalBytes,
      `player: first frame shown after ${s.firstFrameBytes} of ${s.totalBytes} bytes`);
    check(s.nonBlank > 2000, `player: ${s.nonBlank} of 480000 pixels are not background`);
    // The level and frame-rate menus decode the received bytes again.
    const coarse = native(samba, ['--original-connectivity', '--lod', '3', '--temporal-level', '1']);
    await page.select('#lod', '3');
    await page.waitForFunction(() => window.meshwavePlayer.state === 'done', { timeout: 60000 }).catch(() => {});
    await page.select('#tl', '1');
    await page.waitForFunction(() => window.meshwavePlayer.state === 'done' && window.meshwavePlayer.frames < 100,
      { timeout: 60000 }).catch(() => {});
    const m = await page.evaluate(() => ({ ...window.meshwavePlayer }));
    check(m.state === 'done' && m.vertices === coarse.vertices && m.frames === coarse.frames && m.triangles === coarse.triangles,
      `player, level 3 at half rate: ${m.frames} frames of ${m.vertices} vertices, ${m.triangles} triangles (native ${coarse.frames}, ${coarse.vertices}, ${coarse.triangles})`);
    await page.select('#lod', '-1');
    await page.select('#tl', '0');
    await page.waitForFunction(() => window.meshwavePlayer.state === 'done' && window.meshwavePlayer.frames > 100,
      { timeout: 60000 }).catch(() => {});
    const shot = path.join(work, 'player.png');
    await page.screenshot({ path: shot });
    console.log(`     screenshot: ${shot}; decode ${s.decodeMs.toFixed(1)} ms in the page`);

    // Bounded memory: 4 MiB holds 35 of samba's 175 frames; frames left out are
    // decoded again from the kept bytes when the playhead wraps to them.
    await page.goto(`${url}index.html?src=/data/${path.basename(samba)}&maxMB=4`);
    await page.waitForFunction(() => window.meshwavePlayer && (window.meshwavePlayer.state === 'error' ||
      (window.meshwavePlayer.state === 'done' && window.meshwavePlayer.replays > 0 && window.meshwavePlayer.shown >= 0 &&
       window.meshwavePlayer.shown < 10)), { timeout: 60000 }).catch(() => {});
    const b = await page.evaluate(() => ({ ...window.meshwavePlayer }));
    check(b.state === 'done' && b.frames === n.frames && b.cacheCapacity === Math.floor(4 * 2 ** 20 / (n.vertices * 12)) &&
      b.cachedFrames <= b.cacheCapacity && b.replays > 0 && b.shown < 10 && b.firstFrameHash === first.positions_fnv1a64,
      `player with 4 MiB for frames: ${b.frames} frames, at most ${b.cacheCapacity} kept (${b.cachedFrames}), ` +
      `${b.replays} decodes of the kept bytes, back at frame ${b.shown} (state ${b.state}${b.error ? ', ' + b.error : ''})`);

    // RobotExpressive: its 19 parts drawn with their 3 materials.
    const rn = native(robot, ['--original-connectivity']);
    await page.goto(`${url}index.html?src=/data/${path.basename(robot)}`);
    await page.waitForFunction(() => window.meshwavePlayer && ['done', 'error'].includes(window.meshwavePlayer.state),
      { timeout: 120000 }).catch(() => {});
    const r = await page.evaluate(() => {
      const p = window.meshwavePlayer;
      return { ...p, nonBlank: p.nonBlankPixels() };
    });
    check(r.state === 'done' && r.vertices === rn.vertices && r.materials === rn.materials.length && r.nonBlank > 2000,
      `player, RobotExpressive: ${r.vertices} vertices in ${r.materials} materials, ${r.nonBlank} pixels not background ` +
      `(native ${rn.vertices}, ${rn.materials.length})${r.error ? ', ' + r.error : ''}`);
    const parted = path.join(work, 'player-parts.png');
    await page.screenshot({ path: parted });
    console.log(`     screenshot: ${parted}`);

    // The textured glTF source, on its own connectivity with its UVs and texture.
    const cn = native(cesium, ['--original-connectivity']);
    await page.goto(`${url}index.html?src=/data/${path.basename(cesium)}`);
    await page.waitForFunction(() => window.meshwavePlayer && (window.meshwavePlayer.state === 'error' ||
      (window.meshwavePlayer.state === 'done' && window.meshwavePlayer.texture && window.meshwavePlayer.texture.loaded)),
      { timeout: 120000 }).catch(() => {});
    const c = await page.evaluate(() => {
      const p = window.meshwavePlayer;
      return { ...p, nonBlank: p.nonBlankPixels() };
    });
    check(c.state === 'done' && c.vertices === cn.vertices && c.triangles === cn.triangles,
      `player, CesiumMan: ${c.vertices} vertices, ${c.triangles} triangles (native ${cn.vertices}, ${cn.triangles})${c.error ? ', ' + c.error : ''}`);
    const uv = cn.attributes.find((a) => a.name === 'TEXCOORD_0');
    const puv = (c.attributes || []).find((a) => a.name === 'TEXCOORD_0');
    check(uv && puv && puv.hash === uv.values_fnv1a64, `player, CesiumMan: TEXCOORD_0 ${puv && puv.hash} (native ${uv && uv.values_fnv1a64})`);
    check(c.texture && c.texture.loaded && c.texture.bytes === cn.texture_bytes,
      `player, CesiumMan: texture ${c.texture ? c.texture.mimeType + ', ' + c.texture.bytes + ' bytes, loaded ' + c.texture.loaded : 'none'}`);
    check(c.nonBlank > 2000, `player, CesiumMan: ${c.nonBlank} pixels are not background`);
    const textured = path.join(work, 'player-textured.png');
    await page.screenshot({ path: textured });
    console.log(`     screenshot: ${textured}`);

    // encode the glTF, decode -o .glb: three.js's GLTFLoader reads back the input's own mesh
    // (vertex count, triangles, UVs bit for bit with --attribute-bits 0) and its texture.
    const exact = encode(path.join(data, 'gltf', 'CesiumMan.gltf'), path.join(work, 'cesium-exact.mwv'),
      ['--mode', 'iv', '--rate', '4', '--texture', '--attribute-bits', '0']);
    const glb = path.join(work, 'cesium.glb');
    execFileSync(cli, ['decode', exact, '--original-connectivity', '-o', glb], { stdio: 'ignore' });
    copyFileSync(path.join(data, 'gltf', 'CesiumMan.gltf'), path.join(work, 'CesiumMan.gltf'));
    const load = (src) => page.evaluate(async (src) => {
      const { GLTFLoader } = await import('three/addons/loaders/GLTFLoader.js');
      const { fnv1a64, fnvHex, bytesOf } = await import('./meshwave.mjs');
      const gltf = await new GLTFLoader().loadAsync(src);
      let mesh = null;
      gltf.scene.traverse((o) => { if (o.isMesh && !mesh) mesh = o; });
      if (!mesh) return { error: 'no mesh' };
      const geo = mesh.geometry;
      const uv = geo.getAttribute('uv');
      return {
        vertices: geo.getAttribute('position').count,
        triangles: geo.index ? geo.index.count / 3 : 0,
        uvHash: uv ? fnvHex(fnv1a64(bytesOf(uv.array))) : null,
        morphTargets: (geo.morphAttributes.position || []).length,
        animations: gltf.animations.length,
        texture: !!(mesh.material && mesh.material.map && mesh.material.map.image),
      };
    }, src);
    const g = await load(`/data/${path.basename(glb)}`);
    const input = await load('/data/CesiumMan.gltf');
    check(!g.error && !input.error && g.vertices === input.vertices && g.triangles === input.triangles,
      `GLTFLoader: decode -o .glb has ${g.vertices} vertices, ${g.triangles} triangles; the input glTF ${input.vertices}, ${input.triangles}${g.error || input.error ? ', ' + (g.error || input.error) : ''}`);
    check(g.uvHash && g.uvHash === input.uvHash, `GLTFLoader: decode -o .glb TEXCOORD_0 ${g.uvHash}, the input glTF ${input.uvHash}`);
    check(g.morphTargets === cn.frames - 1 && g.animations === 1 && g.texture && input.texture,
      `GLTFLoader: decode -o .glb has ${g.morphTargets} morph targets, ${g.animations} animation, texture ${g.texture}`);
  } finally {
    if (browser) await browser.close();
    server.kill();
  }
}
await browserTest();

console.log(`${checks - failures} of ${checks} checks passed`);
process.exit(failures ? 1 : 0);
