// Scrolling traces: a few series against time (the samples' own clock), the last
// `span` seconds, auto-scaled; the heading's jumps across 0/360 are not joined.
export class Trace {
  constructor(canvas, series, { span = 20, wraps = [] } = {}) {
    this.canvas = canvas;
    this.series = series; // [{name, color}]
    this.span = span;
    this.wraps = new Set(wraps);
    this.t = [];
    this.values = series.map(() => []);
  }

  push(t, values) {
    if (this.t.length && t < this.t[this.t.length - 1]) this.clear(); // the source started again
    this.t.push(t);
    values.forEach((v, i) => this.values[i].push(v));
    while (this.t.length && this.t[0] < t - this.span) {
      this.t.shift();
      this.values.forEach((list) => list.shift());
    }
  }

  clear() {
    this.t = [];
    this.values = this.series.map(() => []);
  }

  draw() {
    const g = this.canvas.getContext("2d");
    const w = this.canvas.width, h = this.canvas.height;
    g.clearRect(0, 0, w, h);
    if (this.t.length < 2) return;
    let lo = Infinity, hi = -Infinity;
    for (const list of this.values) for (const v of list) if (v != null) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    if (!isFinite(lo)) return;
    if (hi - lo < 1e-6) { hi += 1; lo -= 1; }
    const pad = (hi - lo) * 0.08;
    lo -= pad; hi += pad;
    const t1 = this.t[this.t.length - 1], t0 = t1 - this.span;
    const x = (t) => ((t - t0) / this.span) * (w - 40);
    const y = (v) => h - ((v - lo) / (hi - lo)) * h;
    g.strokeStyle = "#2a323c";
    g.lineWidth = 1;
    if (lo < 0 && hi > 0) { g.beginPath(); g.moveTo(0, y(0)); g.lineTo(w - 40, y(0)); g.stroke(); }
    g.fillStyle = "#8a96a3";
    g.font = "10px sans-serif";
    g.fillText(hi.toFixed(hi - lo > 20 ? 0 : 1), w - 38, 10);
    g.fillText(lo.toFixed(hi - lo > 20 ? 0 : 1), w - 38, h - 3);
    this.series.forEach((s, i) => {
      const list = this.values[i];
      g.strokeStyle = s.color;
      g.lineWidth = s.dashed ? 1 : 1.5;
      g.setLineDash(s.dashed ? [4, 3] : []);
      g.beginPath();
      let open = false, last = null;
      for (let k = 0; k < list.length; k++) {
        const v = list[k];
        if (v == null) { open = false; continue; }
        const jump = last != null && this.wraps.has(i) && Math.abs(v - last) > 180;
        if (!open || jump) g.moveTo(x(this.t[k]), y(v)); else g.lineTo(x(this.t[k]), y(v));
        open = true;
        last = v;
      }
      g.stroke();
    });
    g.setLineDash([]);
    let at = 4;
    g.font = "11px sans-serif";
    for (const s of this.series) {
      g.fillStyle = s.color;
      g.fillText(s.name, at, 12);
      at += g.measureText(s.name).width + 10;
    }
  }
}
