// Data loading, apart from the drawing: the page carries one JSON object (written by
// `tetherland report` from trajectory.csv and summary.json) in <script id="tl-data">.
// Shape: {kind: "run" | "campaign", runs: [{name, dir, rows_total, frame_rows,
// columns: {name: [number|null]}, peaks: {name: {t: [s], v: [number]}}, stop: {t_s, reason}
// | null, summary: object|null}]}. Columns are read by name; extra ones are kept.
// A long run is decimated for the page (never in the CSV): `columns` holds uniformly spaced
// frames (CSV rows `frame_rows` of `rows_total`), and `peaks` each bucket's minimum and
// maximum that are not frames, so the plots keep every peak.

// A run with helpers over its columns.
export class Run {
  constructor(raw) {
    this.name = String(raw.name ?? 'run');
    this.dir = String(raw.dir ?? '');
    this.columns = raw.columns ?? {};
    this.summary = raw.summary ?? null;
    const t = this.columns.t;
    if (!Array.isArray(t) || t.length === 0) throw new Error(`run ${this.name}: no column t`);
    this.t = t;
    this.length = t.length;
    // The CSV row of each frame, and the CSV's row count (all rows when not decimated).
    this.frameRows = Array.isArray(raw.frame_rows) ? raw.frame_rows : t.map((_, i) => i);
    this.rowsTotal = Number.isInteger(raw.rows_total) ? raw.rows_total : t.length;
    this.decimated = this.length < this.rowsTotal;
    this.peaks = raw.peaks ?? {};
    this.stop = raw.stop ?? null;
  }
  // Samples of the named columns on one time axis, for a plot: the frames and every peak
  // of those columns, in time order. Returns {t, ys: [[value|null|undefined]], frameAt}:
  // undefined where a column has no sample at that time (another column's peak; the line
  // joins across it), null where it is not applicable (a gap); frameAt[k] is the index in
  // t of frame k.
  aligned(names) {
    const extra = [];
    names.forEach((n, s) => {
      const p = this.peaks[n];
      if (p) p.t.forEach((time, k) => extra.push([time, s, p.v[k]]));
    });
    extra.sort((a, b) => a[0] - b[0]);
    const t = [], frameAt = new Array(this.length);
    const ys = names.map(() => []);
    let e = 0;
    const push = (time) => { t.push(time); ys.forEach((y) => y.push(undefined)); };
    for (let k = 0; k <= this.length; k++) {
      const limit = k < this.length ? this.t[k] : Infinity;
      while (e < extra.length && extra[e][0] < limit) {
        const time = extra[e][0];
        if (t.length === 0 || t[t.length - 1] !== time) push(time);
        ys[extra[e][1]][t.length - 1] = extra[e][2];
        e++;
      }
      if (k === this.length) break;
      push(this.t[k]);
      frameAt[k] = t.length - 1;
      names.forEach((n, s) => { ys[s][t.length - 1] = this.columns[n][k]; });
    }
    return { t, ys, frameAt };
  }
  has(name) { return Array.isArray(this.columns[name]); }
  // The column (values, null where not applicable); throws if absent.
  col(name) {
    const c = this.columns[name];
    if (!Array.isArray(c)) throw new Error(`run ${this.name}: no column ${name}`);
    return c;
  }
  // Value of column name at row i, NaN when null or absent.
  at(name, i) {
    const c = this.columns[name];
    const v = c ? c[i] : null;
    return v == null ? NaN : v;
  }
  // Largest row index whose time is <= t (0 before the start).
  indexAt(t) {
    let lo = 0, hi = this.length - 1;
    if (t >= this.t[hi]) return hi;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (this.t[mid] <= t) lo = mid; else hi = mid;
    }
    return lo;
  }
}

// Reads the page's data element; returns {kind, runs: [Run]}.
export function loadData(doc = document) {
  const el = doc.getElementById('tl-data');
  if (!el) throw new Error('report: no data element');
  const raw = JSON.parse(el.textContent);
  if (!raw || !Array.isArray(raw.runs) || raw.runs.length === 0) {
    throw new Error('report: the data holds no run');
  }
  return { kind: raw.kind === 'campaign' ? 'campaign' : 'run', runs: raw.runs.map((r) => new Run(r)) };
}
