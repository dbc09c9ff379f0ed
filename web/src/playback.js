// Playback of a run's joint samples for the 3-D view.

/** Joint samples played back in real time behind the newest sample. */
export class Playback {
  constructor() {
    this.samples = [];
    this.offset = null;  // display time = now − offset [s]
    this.replay = false;  // true: play from the first sample instead of following the newest
  }

  push(samples) {
    for (const s of samples) {
      if (this.samples.length && s.t < this.samples[this.samples.length - 1].t) this.samples.length = 0;
      this.samples.push(s);
    }
    if (this.samples.length > 4000) this.samples.splice(0, this.samples.length - 2000);
  }

  /** q at wall time now [s], or null before the first sample. */
  at(now) {
    const n = this.samples.length;
    if (!n) return null;
    const last = this.samples[n - 1].t;
    if (this.replay) {
      if (this.offset === null || now - this.offset > last + 2) this.offset = now - this.samples[0].t;
    } else if (this.offset === null || now - this.offset > last + 0.5 || now - this.offset < this.samples[0].t - 2) {
      this.offset = now - Math.max(this.samples[0].t, last - 2);
    }
    const t = Math.min(now - this.offset, last);
    let i = 0;
    while (i + 1 < n && this.samples[i + 1].t <= t) ++i;
    if (i + 1 >= n) return this.samples[n - 1].q;
    const a = this.samples[i], b = this.samples[i + 1];
    const w = b.t > a.t ? (t - a.t) / (b.t - a.t) : 1;
    return a.q.map((v, j) => v + w * (b.q[j] - v));
  }
}
