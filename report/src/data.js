// Data loading, apart from the drawing: the page carries one JSON object (written by
// `tetherland report` from trajectory.csv and summary.json) in <script id="tl-data">.
// Shape: {kind: "run" | "campaign", runs: [{name, dir, columns: {name: [number|null]},
// summary: object|null}]}. Columns are read by name; extra ones are kept.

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
