// Time plots of the trajectory player on canvases: one curve per joint over time, its limits as
// dashed lines in the same colour, the time axis below, and a cursor at the current time. The
// curves are drawn once into an offscreen canvas; moving the cursor only copies it back.

/** Colours of the joints, cycled (as `armkin plot` draws them). */
export const COLOURS = ['#1f77b4', '#d62728', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2', '#17becf'];

/** A "nice" step (1, 2 or 5 times a power of ten) for about `count` ticks over `span`. */
function tickStep(span, count) {
  const raw = span / count;
  const p = 10 ** Math.floor(Math.log10(raw));
  for (const m of [1, 2, 5]) if (m * p >= raw) return m * p;
  return 10 * p;
}

function tickText(v, step) {
  const decimals = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
  const text = (Math.abs(v) < step * 1e-9 ? 0 : v).toFixed(decimals);
  return text;
}

const MARGIN = { left: 46, right: 8, top: 18, bottom: 18 };

/** One plot: `title`, the unit text of its y axis, and one series per joint {values, lower,
 *  upper} (limits null or equal: none drawn) over the times `t` (s). */
export class TimePlot {
  constructor(canvas, title, unit, t, series) {
    this.canvas = canvas;
    this.title = title;
    this.unit = unit;
    this.t = t;
    this.series = series;
    this.cursor = t[0];
    this.redraw();
  }

  /** Draws the curves again (after a resize), then the cursor. */
  redraw() {
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(this.canvas.clientWidth, 50);
    const h = Math.max(this.canvas.clientHeight, 40);
    this.canvas.width = Math.round(w * dpr);
    this.canvas.height = Math.round(h * dpr);
    this.size = { w, h, dpr };
    const back = document.createElement('canvas');
    back.width = this.canvas.width;
    back.height = this.canvas.height;
    const g = back.getContext('2d');
    g.scale(dpr, dpr);
    this.drawCurves(g, w, h);
    this.back = back;
    this.setCursor(this.cursor);
  }

  /** The x of time `time` (px). */
  x(time) {
    const t0 = this.t[0];
    const t1 = this.t[this.t.length - 1] > t0 ? this.t[this.t.length - 1] : t0 + 1;
    return MARGIN.left + ((time - t0) / (t1 - t0)) * (this.size.w - MARGIN.left - MARGIN.right);
  }

  drawCurves(g, w, h) {
    let lo = 0, hi = 0;
    const finite = (v) => v !== null && v !== undefined && Number.isFinite(v);
    for (const s of this.series) {
      for (const v of s.values) { if (v < lo) lo = v; if (v > hi) hi = v; }
      if (finite(s.lower) && finite(s.upper) && s.lower < s.upper) {
        lo = Math.min(lo, s.lower);
        hi = Math.max(hi, s.upper);
      }
    }
    if (hi - lo < 1e-12) { lo -= 1; hi += 1; }
    const pad = 0.06 * (hi - lo);
    lo -= pad;
    hi += pad;
    const top = MARGIN.top, bottom = h - MARGIN.bottom;
    const y = (v) => top + ((hi - v) / (hi - lo)) * (bottom - top);
    g.fillStyle = '#fff';
    g.fillRect(0, 0, w, h);
    g.font = '11px system-ui, "DejaVu Sans", sans-serif';
    g.textBaseline = 'middle';
    // Grid and ticks.
    g.strokeStyle = '#e3e7ec';
    g.fillStyle = '#5b6675';
    g.lineWidth = 1;
    const ystep = tickStep(hi - lo, 5);
    g.textAlign = 'right';
    for (let v = Math.ceil(lo / ystep) * ystep; v <= hi; v += ystep) {
      g.beginPath();
      g.moveTo(MARGIN.left, Math.round(y(v)) + 0.5);
      g.lineTo(w - MARGIN.right, Math.round(y(v)) + 0.5);
      g.stroke();
      g.fillText(tickText(v, ystep), MARGIN.left - 4, y(v));
    }
    const t0 = this.t[0], t1 = this.t[this.t.length - 1];
    const tstep = tickStep(Math.max(t1 - t0, 1e-9), 6);
    g.textAlign = 'center';
    for (let v = Math.ceil(t0 / tstep) * tstep; v <= t1 + 1e-12; v += tstep) {
      g.beginPath();
      g.moveTo(Math.round(this.x(v)) + 0.5, top);
      g.lineTo(Math.round(this.x(v)) + 0.5, bottom);
      g.stroke();
      g.fillText(tickText(v, tstep), this.x(v), bottom + 9);
    }
    g.strokeStyle = '#8a95a3';
    g.strokeRect(MARGIN.left + 0.5, top + 0.5, w - MARGIN.left - MARGIN.right - 1, bottom - top - 1);
    g.fillStyle = '#334155';
    g.textAlign = 'left';
    g.font = '600 11px system-ui, "DejaVu Sans", sans-serif';
    g.fillText(`${this.title} (${this.unit})`, MARGIN.left, 8);
    // Limits, dashed, then the curves.
    g.save();
    g.beginPath();
    g.rect(MARGIN.left, top, w - MARGIN.left - MARGIN.right, bottom - top);
    g.clip();
    this.series.forEach((s, k) => {
      const colour = COLOURS[k % COLOURS.length];
      if (finite(s.lower) && finite(s.upper) && s.lower < s.upper) {
        g.setLineDash([5, 4]);
        g.strokeStyle = colour;
        g.lineWidth = 1;
        for (const limit of [s.lower, s.upper]) {
          g.beginPath();
          g.moveTo(MARGIN.left, y(limit));
          g.lineTo(w - MARGIN.right, y(limit));
          g.stroke();
        }
        g.setLineDash([]);
      }
      g.strokeStyle = colour;
      g.lineWidth = 1.6;
      g.beginPath();
      s.values.forEach((v, i) => {
        if (i === 0) g.moveTo(this.x(this.t[i]), y(v));
        else g.lineTo(this.x(this.t[i]), y(v));
      });
      g.stroke();
    });
    g.restore();
  }

  /** Moves the cursor to `time` (s). */
  setCursor(time) {
    this.cursor = time;
    const g = this.canvas.getContext('2d');
    g.setTransform(1, 0, 0, 1, 0, 0);
    g.drawImage(this.back, 0, 0);
    const { h, dpr } = this.size;
    g.scale(dpr, dpr);
    g.strokeStyle = '#17202b';
    g.lineWidth = 1.5;
    g.beginPath();
    g.moveTo(this.x(time), MARGIN.top);
    g.lineTo(this.x(time), h - MARGIN.bottom);
    g.stroke();
  }
}
