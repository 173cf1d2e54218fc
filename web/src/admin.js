// Admin page: statistics and exports, behind the server's --admin-token (sent as a Bearer
// token; kept in this tab's sessionStorage only).
import { api } from './common.js';

const $ = (id) => document.getElementById(id);
const esc = (s) => String(s).replace(/[&<>"']/g, (c) => `&#${c.charCodeAt(0)};`);

function table(rows, cols) {
  const head = cols.map((c) => `<th>${esc(c)}</th>`).join('');
  const body = rows.map((r) => `<tr>${cols.map((c) => `<td>${esc(r[c] ?? '')}</td>`).join('')}</tr>`).join('');
  return `<table><tr>${head}</tr>${body}</table>`;
}

async function load() {
  const token = sessionStorage.getItem('prehend.admin') || '';
  if (!token) return;
  try {
    const s = await api('/api/admin/stats', { token });
    $('error').textContent = '';
    $('stats').classList.remove('hidden');
    const l = s.labels;
    $('summary').textContent = `${s.models} models, ${s.annotators} annotators (${s.sessions} sessions since start), ` +
      `${l.total} labels (good ${l.good}, bad ${l.bad}, flagged careless ${l.flagged}), ` +
      `${s.region_labels} region points, mean labelling time ${s.mean_seconds.toFixed(2)} s; agreement on ` +
      `${s.agreement.label_pairs} label pairs: ${(100 * s.agreement.rate).toFixed(1)}%`;
    $('models').innerHTML = table(s.per_model, ['id', 'name', 'good', 'bad', 'flagged', 'drawn', 'region_labels']);
    $('annotators').innerHTML = table(s.per_annotator.map((a) => ({ ...a, mean_seconds: a.mean_seconds.toFixed(2) })),
      ['handle', 'good', 'bad', 'flagged', 'mean_seconds']);
  } catch (e) {
    $('error').textContent = e.status === 403 || e.status === 401 ? 'Wrong token.' : e.message;
  }
}

async function download(format) {
  const token = sessionStorage.getItem('prehend.admin') || '';
  const res = await fetch(`/api/admin/export?format=${format}`, { headers: { Authorization: `Bearer ${token}` } });
  if (!res.ok) { $('error').textContent = (await res.json()).error; return; }
  const url = URL.createObjectURL(await res.blob());
  const a = document.createElement('a');
  a.href = url;
  a.download = `grasps.${format}`;
  a.click();
  URL.revokeObjectURL(url);
}

$('token-form').addEventListener('submit', (e) => {
  e.preventDefault();
  sessionStorage.setItem('prehend.admin', $('token').value);
  load();
});
$('arff').onclick = () => download('arff');
$('csv').onclick = () => download('csv');
$('reload').onclick = load;
load();
