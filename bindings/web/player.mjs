// The meshwave player: streams a .mwv with fetch(), decodes it in WebAssembly
// as the bytes arrive, and plays the frames with three.js as soon as the first
// GOP is in. Query parameters: src (URL), lod, tl (temporal level), oc (0:
// semiregular mesh instead of the input's connectivity), maxMB (memory for
// decoded frames, default 512: a longer stream keeps only the frames nearest
// ahead of the playhead and decodes the others again from the bytes received).
//
// window.meshwavePlayer exposes the state for scripts (the browser test reads
// it): { state, frames, vertices, triangles, levels, bytes, firstFrameBytes,
// firstFrameHash, decodeMs, error, cachedFrames, cacheCapacity, replays, shown,
// nonBlankPixels() }.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { loadMeshwave, fnv1a64, fnvHex, bytesOf } from './meshwave.mjs';
import { FrameCache } from './frame_cache.mjs';

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);
const background = 0x20242b;

const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
renderer.setSize(window.innerWidth, window.innerHeight);
renderer.setClearColor(background);
document.body.appendChild(renderer.domElement);
const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(40, window.innerWidth / window.innerHeight, 0.001, 1000);
const controls = new OrbitControls(camera, renderer.domElement);
scene.add(new THREE.HemisphereLight(0xffffff, 0x404050, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.8);
sun.position.set(1, 2, 1.5);
scene.add(sun);
const material = new THREE.MeshStandardMaterial({ color: 0xc8b8a0, roughness: 0.7, metalness: 0.0, side: THREE.DoubleSide });
let partMaterials = [];  // one per material of the input's parts (decoder.materials), when it has them
let mesh = null;

// A part's material (glTF's metallic-roughness factors, linear colours).
function partMaterial(m, vertexColors) {
  const [r, g, b, a] = m.base_color;
  return new THREE.MeshStandardMaterial({
    color: new THREE.Color().setRGB(r, g, b, THREE.LinearSRGBColorSpace),
    emissive: new THREE.Color().setRGB(m.emissive[0], m.emissive[1], m.emissive[2], THREE.LinearSRGBColorSpace),
    metalness: m.metallic, roughness: m.roughness, vertexColors,
    transparent: m.alpha_mode === 'BLEND', opacity: m.alpha_mode === 'BLEND' ? a : 1,
    alphaTest: m.alpha_mode === 'MASK' ? m.alpha_cutoff : 0,
    side: m.double_sided ? THREE.DoubleSide : THREE.FrontSide,
  });
}

const status = {
  state: 'idle', attributes: [], materials: 0, texture: null, frames: 0, vertices: 0, triangles: 0, levels: 0, bytes: 0, totalBytes: 0,
  firstFrameBytes: 0, firstFrameHash: null, decodeMs: 0, error: null,
  cachedFrames: 0, cacheCapacity: 0, replays: 0, shown: -1, nonBlankPixels,
};
window.meshwavePlayer = status;

const meshwave = await loadMeshwave({ wasmUrl: new URL('./meshwave_wasm.wasm', import.meta.url).href });
const frameMemory = (Number(params.get('maxMB')) || 512) * 2 ** 20;
let frames = new FrameCache(Infinity);  // Float32Array per decoded frame (copies), bounded in setupMesh
let replaying = false;  // a decode of the kept bytes refilling the cache
let frameRate = 25;
let chunks = [];        // the bytes received, to decode again with another level or frame rate
let playing = true;
let load = 0;           // generation: a new load or option change cancels the one before

function options() {
  return { originalConnectivity: $('oc').checked, lod: Number($('lod').value), temporalLevel: Number($('tl').value) };
}

function showError(e) {
  status.state = 'error';
  status.error = e.message ?? String(e);
  $('error').textContent = status.error;
}

function setupMesh(decoder) {
  if (mesh) {
    scene.remove(mesh);
    mesh.geometry.dispose();
  }
  const geometry = new THREE.BufferGeometry();
  const positions = new THREE.BufferAttribute(new Float32Array(decoder.vertexCount * 3), 3);
  positions.setUsage(THREE.DynamicDrawUsage);
  geometry.setAttribute('position', positions);
  geometry.setIndex(new THREE.BufferAttribute(decoder.triangles, 1));
  // The input's UVs and vertex colours (on its connectivity), and its texture.
  status.attributes = [];
  for (const a of decoder.attributes) {
    status.attributes.push({ name: a.name, components: a.components, hash: fnvHex(fnv1a64(bytesOf(a.values))) });
    if (a.name === 'TEXCOORD_0') geometry.setAttribute('uv', new THREE.BufferAttribute(a.values, 2));
    if (a.name === 'COLOR_0') geometry.setAttribute('color', new THREE.BufferAttribute(a.values, a.components));
  }
  material.vertexColors = !!geometry.getAttribute('color');
  material.map = null;
  material.color.set(0xc8b8a0);
  // The input's parts (glTF primitives, OBJ usemtl groups) each with its material, as
  // groups of the one geometry; a part without one gets the default.
  for (const m of partMaterials) m.dispose();
  partMaterials = [];
  const parts = decoder.parts, materials = decoder.materials;
  if (parts.length && materials.length) {
    partMaterials = materials.map((m) => partMaterial(m, material.vertexColors));
    for (const p of parts)
      geometry.addGroup(p.first_triangle * 3, p.triangle_count * 3, p.material >= 0 ? p.material : partMaterials.length);
  }
  status.materials = partMaterials.length;
  status.texture = null;
  const texture = decoder.texture;
  if (texture && geometry.getAttribute('uv')) {
    status.texture = { mimeType: texture.mimeType, bytes: texture.bytes.length, loaded: false };
    const url = URL.createObjectURL(new Blob([texture.bytes], { type: texture.mimeType }));
    new THREE.TextureLoader().load(url, (map) => {
      map.flipY = false;  // glTF's UV convention
      map.colorSpace = THREE.SRGBColorSpace;
      material.map = map;
      material.color.set(0xffffff);
      material.needsUpdate = true;
      materials.forEach((m, k) => {
        if (!m.base_color_texture) return;
        partMaterials[k].map = map;
        partMaterials[k].needsUpdate = true;
      });
      status.texture.loaded = true;
      URL.revokeObjectURL(url);
    });
  }
  material.needsUpdate = true;
  mesh = new THREE.Mesh(geometry, partMaterials.length ? [...partMaterials, material] : material);
  scene.add(mesh);
  frames.resize(frameMemory / (decoder.vertexCount * 12));
  status.cacheCapacity = frames.capacity;
  status.vertices = decoder.vertexCount;
  status.triangles = decoder.triangleCount;
  status.levels = decoder.levelCount;
  frameRate = decoder.frameRate || 25;
  const lod = $('lod');
  if (lod.options.length !== status.levels + 2) {
    const keep = lod.value;
    lod.innerHTML = '<option value="-1">finest</option>';
    for (let j = 0; j <= status.levels; ++j) lod.add(new Option(String(j), String(j)));
    lod.value = keep;
  }
}

function showFrame(i, fit) {
  if (!mesh || !frames.get(i)) return false;
  const attribute = mesh.geometry.getAttribute('position');
  attribute.array.set(frames.get(i));
  attribute.needsUpdate = true;
  mesh.geometry.computeVertexNormals();
  mesh.geometry.computeBoundingSphere();
  if (fit) {
    const s = mesh.geometry.boundingSphere;
    controls.target.copy(s.center);
    camera.position.copy(s.center).add(new THREE.Vector3(0.3, 0.35, 1).normalize().multiplyScalar(s.radius * 3));
    camera.near = s.radius / 100;
    camera.far = s.radius * 100;
    camera.updateProjectionMatrix();
    controls.update();
  }
  return true;
}

// Frame i left the cache: decode the kept bytes again, keeping what the cache
// wants (the frames nearest ahead of the playhead), until the chunks in hand
// have given frame i and a cache's worth after it.
async function replay(i, generation) {
  if (replaying) return;
  replaying = true;
  ++status.replays;
  const decoder = meshwave.createStreamDecoder(options());
  try {
    let last = -1;
    for (let c = 0; c < chunks.length && last < i + frames.capacity - 1; ++c) {
      if (generation !== load) return;
      decoder.push(chunks[c], (frame, view) => {
        if (frames.wants(frame)) frames.put(frame, view.slice());
        last = frame;
      });
      await new Promise((resolve) => setTimeout(resolve, 0));  // let frames render meanwhile
    }
  } catch (e) {
    showError(e);
  } finally {
    decoder.destroy();
    replaying = false;
  }
}

// Decodes bytes as they come: from the network (a reader) or from chunks kept.
async function decodeStream(source, generation) {
  frames = new FrameCache(frames.capacity);
  status.frames = 0;
  status.decodeMs = 0;
  status.firstFrameHash = null;
  status.firstFrameBytes = 0;
  status.state = 'loading';
  $('error').textContent = '';
  const decoder = meshwave.createStreamDecoder(options());
  let received = 0;
  try {
    for await (const chunk of source) {
      if (generation !== load) return;
      received += chunk.length;
      const t = performance.now();
      decoder.push(chunk, (frame, view) => {
        if (frame === 0) {
          status.firstFrameHash = fnvHex(fnv1a64(bytesOf(view)));
          status.firstFrameBytes = received;
        }
        if (frames.wants(frame)) frames.put(frame, view.slice());
        frames.total = Math.max(frames.total, frame + 1);
      });
      status.decodeMs += performance.now() - t;
      status.frames = frames.total;
      // The shape (counts, triangles) is known once push has returned from the first GOP.
      if (frames.total && status.state === 'loading') {
        setupMesh(decoder);
        status.state = 'playing';
        showFrame(0, true);
      }
    }
    decoder.finish();
    status.state = 'done';
  } catch (e) {
    showError(e);
  } finally {
    decoder.destroy();
  }
}

async function* fromNetwork(response, generation) {
  const total = Number(response.headers.get('content-length')) || 0;
  status.totalBytes = total;
  const reader = response.body.getReader();
  for (;;) {
    const { done, value } = await reader.read();
    if (done || generation !== load) return;
    chunks.push(value);
    status.bytes += value.length;
    yield value;
  }
}

async function* fromKept() {
  for (const c of chunks) yield c;
}

async function openUrl(url) {
  const generation = ++load;
  chunks = [];
  status.bytes = 0;
  try {
    const response = await fetch(url);
    if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
    await decodeStream(fromNetwork(response, generation), generation);
  } catch (e) {
    showError(e);
  }
}

async function openFile(file) {
  const generation = ++load;
  chunks = [];
  status.bytes = file.size;
  status.totalBytes = file.size;
  const reader = file.stream().getReader();
  async function* fromFile() {
    for (;;) {
      const { done, value } = await reader.read();
      if (done || generation !== load) return;
      chunks.push(value);
      yield value;
    }
  }
  await decodeStream(fromFile(), generation);
}

function redecode() {
  if (!chunks.length) return;
  const generation = ++load;
  decodeStream(fromKept(), generation);
}

// Pixels of the canvas, as composited, that differ from the background.
function nonBlankPixels() {
  renderer.render(scene, camera);
  const src = renderer.domElement;
  const copy = document.createElement('canvas');
  copy.width = src.width;
  copy.height = src.height;
  const ctx = copy.getContext('2d');
  ctx.drawImage(src, 0, 0);
  const px = ctx.getImageData(0, 0, copy.width, copy.height).data;
  const [r, g, b] = [(background >> 16) & 255, (background >> 8) & 255, background & 255];
  let n = 0;
  for (let i = 0; i < px.length; i += 4)
    if (Math.abs(px[i] - r) + Math.abs(px[i + 1] - g) + Math.abs(px[i + 2] - b) > 12) ++n;
  return n;
}

$('load').onclick = () => openUrl($('url').value);
$('file').onchange = (e) => e.target.files[0] && openFile(e.target.files[0]);
$('lod').onchange = redecode;
$('tl').onchange = redecode;
$('oc').onchange = redecode;
$('play').onclick = () => {
  playing = !playing;
  $('play').textContent = playing ? 'pause' : 'play';
};
window.addEventListener('resize', () => {
  camera.aspect = window.innerWidth / window.innerHeight;
  camera.updateProjectionMatrix();
  renderer.setSize(window.innerWidth, window.innerHeight);
});

const clock = new THREE.Clock();
let shown = -1;
function tick() {
  requestAnimationFrame(tick);
  if (frames.total) {
    const rate = frameRate / (1 << Number($('tl').value));
    const i = playing ? Math.floor(clock.getElapsedTime() * rate) % frames.total : Math.max(shown, 0);
    frames.playhead = i;
    if (i !== shown) {
      if (showFrame(i, false)) shown = i;
      else replay(i, load);  // shown stays on the last frame in hand
    }
    status.shown = shown;
    status.cachedFrames = frames.size;
  }
  controls.update();
  renderer.render(scene, camera);
  $('stats').textContent =
    `${status.state}  ${(status.bytes / 1024).toFixed(1)} KiB received` +
    (status.totalBytes ? ` of ${(status.totalBytes / 1024).toFixed(1)}` : '') +
    `\n${status.frames} frames of ${status.vertices} vertices, ${status.triangles} triangles` +
    `\ndecode ${status.decodeMs.toFixed(1)} ms` +
    (status.frames ? ` (${((status.frames * status.vertices) / (status.decodeMs * 1000)).toFixed(2)} M vertex-frames/s)` : '') +
    `\nframe ${Math.max(shown, 0)}`;
}
tick();

if (params.has('lod')) $('lod').add(new Option(params.get('lod'), params.get('lod'), true, true));
if (params.has('tl')) $('tl').value = params.get('tl');
if (params.get('oc') === '0') $('oc').checked = false;
if (params.has('src')) {
  $('url').value = params.get('src');
  openUrl(params.get('src'));
}
