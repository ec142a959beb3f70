// Time-series plots (uPlot) of the main states and inputs. Their cursor follows the
// replay's time, and their legends show the plotted values at that time; a click on a
// plot seeks the replay there.
import uPlot from 'uplot';

const DEG = 180 / Math.PI;
const C = { x: '#1f77b4', y: '#d62728', z: '#2ca02c', w: '#9467bd' };

// The charts: each series takes a column, a scale and a colour; dashed ones are the deck's.
const CHARTS = [
  { id: 'position', title: 'Position, NED (m): helicopter solid, deck dashed', series: [
    ['x', 'x', 1, C.x], ['y', 'y', 1, C.y], ['z', 'z', 1, C.z],
    ['x_s', 'x_s', 1, C.x, true], ['y_s', 'y_s', 1, C.y, true], ['z_s', 'z_s', 1, C.z, true]] },
  { id: 'attitude', title: 'Attitude (deg): helicopter solid, deck dashed', series: [
    ['phi', 'φ', DEG, C.x], ['theta', 'θ', DEG, C.y], ['psi', 'ψ', DEG, C.z],
    ['phi_s', 'φ_s', DEG, C.x, true], ['theta_s', 'θ_s', DEG, C.y, true],
    ['psi_s', 'ψ_s', DEG, C.z, true]] },
  { id: 'inputs', title: 'Inputs: flapping a, b (rad), collective δcol, pedal δped', series: [
    ['a', 'a', 1, C.x], ['b', 'b', 1, C.y], ['dcol', 'δcol', 1, C.z], ['dped', 'δped', 1, C.w]] },
  { id: 'tension', title: 'Tether tension (N)', series: [['F', 'F', 1, C.x]] },
];

const fmt = (v) => (v == null || Number.isNaN(v) ? '—' : Number(v).toPrecision(6));

// Builds the charts in container; returns {setIndex(i)}.
export function createPlots(container, run, onSeek) {
  const charts = [];
  for (const spec of CHARTS) {
    const present = spec.series.filter(([col]) => run.has(col));
    if (present.length === 0) continue;
    const box = document.createElement('div');
    box.className = 'plot';
    box.id = `plot-${spec.id}`;
    box.innerHTML = `<h3>${spec.title}</h3>`;
    container.appendChild(box);
    const data = [run.t];
    for (const [col, , scale] of present) {
      data.push(scale === 1 ? run.col(col) : run.col(col).map((v) => (v == null ? null : v * scale)));
    }
    const opts = {
      width: Math.max(380, box.clientWidth - 8 || 420),
      height: 220,
      cursor: { y: false, drag: { x: false, y: false } },
      scales: { x: { time: false } },
      axes: [{ label: 't (s)' }, {}],
      series: [
        { label: 't (s)', value: (u, v) => fmt(v) },
        ...present.map(([col, label, , stroke, dashed]) => ({
          label, stroke, width: 1.5, dash: dashed ? [6, 4] : undefined, value: (u, v) => fmt(v),
          column: col,
        })),
      ],
    };
    const u = new uPlot(opts, data, box);
    u.over.addEventListener('click', () => { if (u.cursor.idx != null) onSeek(u.cursor.idx); });
    u.over.addEventListener('mouseleave', () => setTimeout(() => sync(u), 0));
    charts.push(u);
  }
  let index = 0;
  // The cursor line at the replay's time, and the legend at exactly its row.
  const sync = (u) => {
    u.setCursor({ left: u.valToPos(run.t[index], 'x'), top: 10 });
    if (u.cursor.idx !== index) u.setLegend({ idx: index });
  };
  window.addEventListener('resize', () => {
    for (const u of charts) u.setSize({ width: Math.max(380, u.root.parentNode.clientWidth - 8), height: 220 });
    charts.forEach(sync);
  });
  return {
    charts,
    setIndex(i) {
      index = i;
      charts.forEach(sync);
    },
  };
}
