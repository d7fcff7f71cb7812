// meshwave's decoder in WebAssembly: an ES module for browsers and node.
//
//   import { loadMeshwave } from './meshwave.mjs';
//   const mw = await loadMeshwave();
//   const decoder = mw.createStreamDecoder({ originalConnectivity: true });
//   const reader = (await fetch(url)).body.getReader();
//   for (let r; !(r = await reader.read()).done;)
//     decoder.push(r.value, (frame, positions) => { /* a view, valid during the call */ });
//   decoder.finish();  // throws unless the stream ended
//   decoder.destroy();
//
// Errors are thrown as MeshwaveError with the C API's code and the decoder's
// message (syntax element and byte offset). Limits are those of the C API.

import createMeshwaveModule from './meshwave_wasm.mjs';

// The C API's numbers (meshwave_c.h), never renumbered.
export const Status = Object.freeze({
  OK: 0,
  INVALID_ARGUMENT: 1,
  IO: 2,
  PARSE: 3,
  INVALID_DATA: 4,
  LIMIT: 5,
  UNSUPPORTED: 6,
  CANCELLED: 7,
  NEEDS_MORE_DATA: 100,
});
const statusName = Object.fromEntries(Object.entries(Status).map(([k, v]) => [v, k]));

export class MeshwaveError extends Error {
  constructor(code, message) {
    super(message);
    this.name = 'MeshwaveError';
    this.code = code;
    this.status = statusName[code] ?? `UNKNOWN_${code}`;
  }
}

const isNode = typeof process === 'object' && typeof process.versions === 'object' && !!process.versions.node;

// options: wasmBinary (bytes of meshwave_wasm.wasm) or wasmUrl; by default the
// file next to this module (read from disk under node, fetched in a browser).
export async function loadMeshwave(options = {}) {
  const moduleOptions = {};
  if (options.wasmBinary) {
    moduleOptions.wasmBinary = options.wasmBinary;
  } else if (isNode) {
    const { readFile } = await import('node:fs/promises');
    moduleOptions.wasmBinary = await readFile(new URL('./meshwave_wasm.wasm', import.meta.url));
  } else if (options.wasmUrl) {
    moduleOptions.locateFile = (path) => (path.endsWith('.wasm') ? options.wasmUrl : path);
  }
  const module = await createMeshwaveModule(moduleOptions);
  return new Meshwave(module);
}

class Meshwave {
  constructor(module) {
    this.module = module;
    this.decoders = new Map();
    this.nextId = 1;
    module.meshwaveFrame = (id, frame, ptr, count) => {
      const d = this.decoders.get(id);
      return d ? d._deliver(frame, ptr, count) : 0;
    };
  }

  // { maxVertices, maxFrames, maxMemoryBytes } of the C API.
  get defaultLimits() {
    const m = this.module;
    return {
      maxVertices: m._meshwave_default_limit(0),
      maxFrames: m._meshwave_default_limit(1),
      maxMemoryBytes: m._meshwave_default_limit(2),
    };
  }

  // options: originalConnectivity (bool), lod (-1 = finest), temporalLevel
  // (every 2^k-th frame), limits { maxVertices, maxFrames, maxMemoryBytes }.
  createStreamDecoder(options = {}) {
    return new StreamDecoder(this, options);
  }

  // The whole stream at once: { frames: [Float32Array], vertexCount, triangles, frameRate }.
  decode(bytes, options = {}) {
    const d = this.createStreamDecoder(options);
    try {
      const frames = d.push(bytes);
      d.finish();
      return { frames, vertexCount: d.vertexCount, triangles: d.triangles, frameRate: d.frameRate };
    } finally {
      d.destroy();
    }
  }
}

class StreamDecoder {
  constructor(owner, options) {
    this.owner = owner;
    this.module = owner.module;
    const limits = options.limits ?? {};
    this.handle = this.module._meshwave_create(
      options.originalConnectivity ? 1 : 0,
      options.lod ?? -1,
      options.temporalLevel ?? 0,
      limits.maxVertices ?? 0,
      limits.maxFrames ?? 0,
      limits.maxMemoryBytes ?? 0,
    );
    if (!this.handle) throw new MeshwaveError(Status.LIMIT, 'out of memory creating the decoder');
    this.id = owner.nextId++;
    owner.decoders.set(this.id, this);
    this.onFrame = null;
    this.callbackError = null;
    this.bytesPushed = 0;
  }

  _deliver(frame, ptr, count) {
    // A fresh view every time: the memory may have grown since the last frame.
    const view = new Float32Array(this.module.HEAPF32.buffer, ptr, count * 3);
    try {
      return this.onFrame(frame, view, count) === false ? 0 : 1;
    } catch (e) {
      this.callbackError = e;  // rethrown by push once the decoder has returned
      return 0;
    }
  }

  _check(code) {
    if (code === Status.OK) return;
    const m = this.module;
    throw new MeshwaveError(code, m.UTF8ToString(m._meshwave_error_message(this.handle)));
  }

  // Pushes bytes (Uint8Array, ArrayBuffer or a view), any split of the stream.
  // With onFrame(frame, positions, vertexCount): called for every frame that
  // became decodable, positions a Float32Array view into WebAssembly memory,
  // valid only during the call (copy it to keep it); return false to stop.
  // Without: returns the frames as copies, [{ frame, positions }].
  push(bytes, onFrame) {
    if (!this.handle) throw new MeshwaveError(Status.INVALID_ARGUMENT, 'decoder destroyed');
    const data = bytes instanceof Uint8Array ? bytes
      : ArrayBuffer.isView(bytes) ? new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength)
      : new Uint8Array(bytes);
    const out = [];
    this.onFrame = onFrame ?? ((frame, view) => { out.push({ frame, positions: view.slice() }); });
    this.callbackError = null;
    const m = this.module;
    const ptr = data.length ? m._malloc(data.length) : 0;
    if (data.length && !ptr) throw new MeshwaveError(Status.LIMIT, `out of memory for a chunk of ${data.length} bytes`);
    try {
      if (data.length) m.HEAPU8.set(data, ptr);
      const code = m._meshwave_push(this.handle, ptr, data.length, this.id);
      this.bytesPushed += data.length;
      if (this.callbackError) throw this.callbackError;
      this._check(code);
    } finally {
      if (ptr) m._free(ptr);
      this.onFrame = null;
    }
    return out;
  }

  // True when the stream has ended; false while it needs more data; throws the error.
  get ended() {
    const code = this.module._meshwave_finish(this.handle);
    if (code === Status.NEEDS_MORE_DATA) return false;
    this._check(code);
    return true;
  }

  // Throws unless the stream has ended (a cut stream: NEEDS_MORE_DATA).
  finish() {
    const code = this.module._meshwave_finish(this.handle);
    if (code === Status.NEEDS_MORE_DATA)
      throw new MeshwaveError(code, `stream cut: it has not ended after ${this.bytesPushed} bytes`);
    this._check(code);
  }

  // The output's shape, known once the first GOP is decoded (0 / empty before).
  get vertexCount() { return this.module._meshwave_vertex_count(this.handle); }
  get triangleCount() { return this.module._meshwave_triangle_count(this.handle); }
  get frameRate() { return this.module._meshwave_frame_rate(this.handle); }
  // Spatial levels (lod 0 .. levels), known once the first GOP is decoded.
  get levelCount() { return this.module._meshwave_level_count(this.handle); }
  get triangles() {
    const m = this.module;
    const n = this.triangleCount;
    if (n === 0) return new Uint32Array(0);
    const ptr = m._malloc(n * 12);
    if (!ptr) throw new MeshwaveError(Status.LIMIT, 'out of memory for the triangles');
    try {
      this._check(m._meshwave_triangles(this.handle, ptr));
      return new Uint32Array(m.HEAPU32.buffer, ptr, n * 3).slice();
    } finally {
      m._free(ptr);
    }
  }

  // With polygons (an OBJ's, PLY's or OFF's faces of more than 3 corners), on
  // the input's connectivity at the finest level: each face's corner count,
  // face i being the next count - 2 triangles, the fan of its corners; empty
  // when every face is a triangle. Known once the first GOP is decoded.
  get faces() {
    const m = this.module;
    const n = m._meshwave_face_count(this.handle);
    if (n === 0) return new Uint32Array(0);
    const ptr = m._malloc(n * 4);
    if (!ptr) throw new MeshwaveError(Status.LIMIT, 'out of memory for the faces');
    try {
      this._check(m._meshwave_face_corners(this.handle, ptr));
      return new Uint32Array(m.HEAPU32.buffer, ptr, n).slice();
    } finally {
      m._free(ptr);
    }
  }

  // The input's static vertex attributes (on its connectivity, finest level),
  // once the first GOP is decoded: [{ name, components, values: Float32Array }].
  get attributes() {
    const m = this.module;
    const out = [];
    const n = m._meshwave_attribute_count(this.handle);
    for (let i = 0; i < n; ++i) {
      const name = m.UTF8ToString(m._meshwave_attribute_name(this.handle, i));
      const components = m._meshwave_attribute_components(this.handle, i);
      const count = this.vertexCount * components;
      const ptr = m._malloc(count * 4);
      if (!ptr) throw new MeshwaveError(Status.LIMIT, `out of memory for attribute ${name}`);
      try {
        this._check(m._meshwave_attribute_values(this.handle, i, ptr));
        out.push({ name, components, values: new Float32Array(m.HEAPF32.buffer, ptr, count).slice() });
      } finally {
        m._free(ptr);
      }
    }
    return out;
  }

  // The input's parts (a glTF input's primitives), on its connectivity at the
  // finest level: [{ name, first_vertex, vertex_count, first_triangle,
  // triangle_count, material }] (material: an index into materials, -1: none).
  get parts() {
    const m = this.module;
    const out = [];
    const ptr = m._malloc(5 * 4);
    if (!ptr) throw new MeshwaveError(Status.LIMIT, 'out of memory for the parts');
    try {
      for (let i = 0, n = m._meshwave_part_count(this.handle); i < n; ++i) {
        const name = m.UTF8ToString(m._meshwave_part(this.handle, i, ptr));
        const v = new Int32Array(m.HEAP32.buffer, ptr, 5);
        out.push({ name, first_vertex: v[0], vertex_count: v[1], first_triangle: v[2], triangle_count: v[3], material: v[4] });
      }
    } finally {
      m._free(ptr);
    }
    return out;
  }

  // Their materials: [{ name, base_color, metallic, roughness, emissive,
  // alpha_mode ('OPAQUE', 'MASK', 'BLEND'), alpha_cutoff, double_sided, base_color_texture }].
  get materials() {
    const m = this.module;
    const out = [];
    const ptr = m._malloc(13 * 4);  // mw_material
    if (!ptr) throw new MeshwaveError(Status.LIMIT, 'out of memory for the materials');
    try {
      for (let i = 0, n = m._meshwave_material_count(this.handle); i < n; ++i) {
        const name = m.UTF8ToString(m._meshwave_material(this.handle, i, ptr));
        const f = new Float32Array(m.HEAPF32.buffer, ptr, 13), u = new Uint32Array(m.HEAPU32.buffer, ptr, 13);
        out.push({
          name, base_color: [f[0], f[1], f[2], f[3]], metallic: f[4], roughness: f[5], emissive: [f[6], f[7], f[8]],
          alpha_mode: ['OPAQUE', 'MASK', 'BLEND'][u[9]] ?? 'OPAQUE', alpha_cutoff: f[10], double_sided: u[11] !== 0,
          base_color_texture: u[12] !== 0,
        });
      }
    } finally {
      m._free(ptr);
    }
    return out;
  }

  // The input's base color texture when the stream carries it: { mimeType, bytes } or null.
  get texture() {
    const m = this.module;
    const size = m._meshwave_texture_size(this.handle);
    if (!size) return null;
    const ptr = m._malloc(size);
    if (!ptr) throw new MeshwaveError(Status.LIMIT, 'out of memory for the texture');
    try {
      this._check(m._meshwave_texture_bytes(this.handle, ptr));
      return { mimeType: m.UTF8ToString(m._meshwave_texture_mime_type(this.handle)), bytes: m.HEAPU8.slice(ptr, ptr + size) };
    } finally {
      m._free(ptr);
    }
  }

  destroy() {
    if (!this.handle) return;
    this.module._meshwave_destroy(this.handle);
    this.owner.decoders.delete(this.id);
    this.handle = 0;
  }
}

// FNV-1a 64 of bytes, continuing from state (a BigInt-free version: two 32-bit
// halves), as the native decoder's --json prints it.
export function fnv1a64(bytes, state = { hi: 0xcbf29ce4, lo: 0x84222325 }) {
  let { hi, lo } = state;
  for (let i = 0; i < bytes.length; ++i) {
    const x = (lo ^ bytes[i]) >>> 0;
    // (hi:x) * (2^40 + 0x1b3) mod 2^64
    const pl = x * 0x1b3;
    const carry = Math.floor(pl / 4294967296);
    lo = pl % 4294967296;
    hi = (hi * 0x1b3 + carry + (x % 16777216) * 256) % 4294967296;
  }
  return { hi, lo };
}

export function fnvHex(state) {
  return state.hi.toString(16).padStart(8, '0') + state.lo.toString(16).padStart(8, '0');
}

export function bytesOf(typedArray) {
  return new Uint8Array(typedArray.buffer, typedArray.byteOffset, typedArray.byteLength);
}
