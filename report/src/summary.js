// The run's summary metrics (summary.json) as a table.

const esc = (v) => String(v).replace(/[&<>"]/g, (c) => `&#${c.charCodeAt(0)};`);
const num = (v, digits = 3) => (typeof v === 'number' && Number.isFinite(v) ? v.toPrecision(digits) : '—');

// Fills el with the metrics of run.summary (over t >= settle).
export function renderSummary(el, run) {
  const s = run.summary;
  if (!s) {
    el.textContent = 'No summary.json in this run\'s folder.';
    return;
  }
  const att = s.max_abs_att_err_deg ?? {};
  const f = s.inputs?.F ?? {};
  const rows = [
    ['status', `<span class="${esc(s.status)}">${esc(s.status ?? '—')}</span>${s.reason ? ` (${esc(s.reason)})` : ''}`],
    ['scenario', esc(s.scenario ?? run.name)],
    ['simulated', `${num(s.sim_time_s)} s of ${num(s.duration_s)} s`],
    ['metrics window', `t ≥ ${num(s.settle_s)} s`],
    ['max |x − x_S|', `${num(s.max_abs_x_rel_m)} m`],
    ['max |y − y_S|', `${num(s.max_abs_y_rel_m)} m`],
    ['max |z − z_d|', `${num(s.max_abs_z_err_m * 1e3)} mm`],
    ['max attitude error φ, θ, ψ', `${num(att.phi)}°, ${num(att.theta)}°, ${num(att.psi)}°`],
    ['tension F', `${num(f.min)} … ${num(f.max)} N`],
    ['HLC solves, unmet', `${s.hlc?.solves ?? '—'}, ${s.hlc?.failures ?? '—'}`],
    ['HLC max residual', `${num(s.hlc?.max_residual)} N m`],
    ['real-time factor', `${num(s.real_time_factor)}×`],
  ];
  if (s.estimation) rows.push(['estimation', 'present (see summary.json)']);
  el.innerHTML = `<table>${rows.map(([k, v]) => `<tr><td>${k}</td><td>${v}</td></tr>`).join('')}</table>`;
}
