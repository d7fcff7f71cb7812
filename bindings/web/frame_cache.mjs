// The player's store of decoded frames, bounded: at most `capacity` frames
// (from a memory budget). When it is full, a frame goes in only if it is
// nearer ahead of the playhead, in loop order, than the farthest one kept,
// which it then replaces. A long stream thus plays in bounded memory: frames
// left out are decoded again from the kept bytes when the playhead needs them.
export class FrameCache {
  constructor(capacity) {
    this.capacity = Math.max(2, Math.floor(capacity));
    this.frames = new Map();
    this.total = 0;     // frames decoded so far (the loop's length)
    this.playhead = 0;
  }

  // How far frame k is ahead of the playhead, in loop order.
  ahead(k) {
    const n = Math.max(this.total, k + 1);
    return (k - this.playhead + n) % n;
  }

  farthest() {
    let far = -1, distance = -1;
    for (const k of this.frames.keys()) {
      const d = this.ahead(k);
      if (d > distance) [far, distance] = [k, d];
    }
    return [far, distance];
  }

  // Whether put(k) would keep frame k (so that a caller copies it only then).
  wants(k) {
    return this.frames.has(k) || this.frames.size < this.capacity || this.ahead(k) < this.farthest()[1];
  }

  put(k, data) {
    this.total = Math.max(this.total, k + 1);
    if (this.frames.has(k)) return true;
    if (this.frames.size >= this.capacity) {
      const [far, distance] = this.farthest();
      if (this.ahead(k) >= distance) return false;
      this.frames.delete(far);
    }
    this.frames.set(k, data);
    return true;
  }

  // A new capacity: the farthest frames ahead leave until the rest fit.
  resize(capacity) {
    this.capacity = Math.max(2, Math.floor(capacity));
    while (this.frames.size > this.capacity) this.frames.delete(this.farthest()[0]);
  }

  get(k) {
    return this.frames.get(k);
  }

  get size() {
    return this.frames.size;
  }
}
