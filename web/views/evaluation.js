// prehend evaluate --html: seed 000's classifier comparison. Tables and bar charts laid out like
// its Figs. 7 (training, 10-fold CV) and 8 (testing), or the by-object means with their standard
// deviations; ROC curves, reliability curves, the f5 distribution per class (Fig. 10) and MLP
// precision by hidden layers (Fig. 11). Data: learn::evaluate_classifiers (docs/learning.md).
import { Chart, registerables } from 'chart.js';
import { reportData } from './_common.js';

Chart.register(...registerables);
const data = reportData();
const root = document.getElementById('prehend-root');
const palette = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2', '#7f7f7f', '#bcbd22'];
const fmt = (v) => (typeof v === 'number' ? v.toFixed(3) : '–');

function el(tag, attrs = {}, text = '') {
  const e = document.createElement(tag);
  Object.entries(attrs).forEach(([k, v]) => e.setAttribute(k, v));
  if (text) e.textContent = text;
  return e;
}
function section(title, note) {
  const s = el('section');
  s.appendChild(el('h2', {}, title));
  if (note) s.appendChild(el('p', { class: 'note' }, note));
  root.appendChild(s);
  return s;
}
function table(parent, header, rows) {
  const t = el('table');
  const tr = el('tr');
  header.forEach((h) => tr.appendChild(el('th', {}, h)));
  t.appendChild(tr);
  rows.forEach((r) => {
    const row = el('tr');
    r.forEach((c) => row.appendChild(el('td', {}, typeof c === 'number' ? fmt(c) : String(c))));
    t.appendChild(row);
  });
  parent.appendChild(t);
}
function chart(parent, config, height = 300) {
  const box = el('div', { style: `position:relative;height:${height}px;max-width:900px` });
  const canvas = el('canvas');
  box.appendChild(canvas);
  parent.appendChild(box);
  config.options = Object.assign({ responsive: true, maintainAspectRatio: false, animation: false }, config.options || {});
  return new Chart(canvas, config);
}
function metricBars(parent, names, series, title) {
  chart(parent, {
    type: 'bar',
    data: {
      labels: names,
      datasets: series.map((s, i) => ({ label: s.label, data: s.values, backgroundColor: palette[i] })),
    },
    options: { plugins: { title: { display: true, text: title } }, scales: { y: { min: 0, max: 1 } } },
  });
}

const style = el('style');
style.textContent = `body{font-family:sans-serif;margin:1.5em;color:#222} table{border-collapse:collapse;margin:.5em 0 1em}
td,th{border:1px solid #ccc;padding:.25em .6em;text-align:right} th{background:#f3f3f3} td:first-child{text-align:left}
.note{color:#555;max-width:60em}`;
document.head.appendChild(style);
root.appendChild(el('p', { class: 'note' },
  `${data.rows} labels (${data.class_counts.good} good, ${data.class_counts.bad} bad)` +
  (data.objects ? ` on ${data.objects} objects` : '') + `, seed ${data.seed}, threshold ${data.threshold}. ` +
  (data.has_truth ? 'Synthetic data: "truth" columns score against the simulated annotators\' noise-free judgement.' : '')));

const names = data.classifiers.map((c) => c.name);
const truthCols = data.has_truth ? ['truth P', 'truth R', 'truth F1'] : [];
function rowOf(name, block) {
  const l = block.labels;
  const r = [name, l.precision, l.recall, l.f1, l.auc ?? '–'];
  if (data.has_truth && block.truth) r.push(block.truth.precision, block.truth.recall, block.truth.f1);
  return r;
}

if (data.protocol === 'paper') {
  for (const [part, title] of [['cv', `Training performance: ${data.folds}-fold cross-validation on ${data.train_rows} rows (seed 000 Fig. 7)`],
                               ['test', `Testing performance on ${data.test_rows} held-out rows (seed 000 Fig. 8)`]]) {
    const s = section(title);
    table(s, ['classifier', 'precision', 'recall', 'F1', 'AUC', ...truthCols],
      [...data.classifiers.map((c) => rowOf(c.name, c[part])), rowOf('majority baseline', data.baseline[part])]);
    metricBars(s, names, ['precision', 'recall', 'f1'].map((k) => ({ label: k, values: data.classifiers.map((c) => c[part].labels[k]) })), title);
  }
} else {
  const s = section(`By object: ${data.repeats} splits, no object in both training and test`, 'mean ± standard deviation over the splits');
  const ms = (x) => (x && typeof x.mean === 'number' ? `${x.mean.toFixed(3)} ± ${x.sd.toFixed(3)}` : '–');
  const rows = [...data.classifiers.map((c) => [c.name, c.summary]), ['majority baseline', data.baseline.summary]].map(([n, sm]) => {
    const r = [n, ...['precision', 'recall', 'f1', 'auc'].map((k) => ms(sm.labels[k]))];
    if (data.has_truth && sm.truth) r.push(...['precision', 'recall', 'f1'].map((k) => ms(sm.truth[k])));
    return r;
  });
  table(s, ['classifier', 'precision', 'recall', 'F1', 'AUC', ...truthCols], rows);
  metricBars(s, names, ['precision', 'recall', 'f1'].map((k) => ({ label: k, values: data.classifiers.map((c) => c.summary.labels[k].mean) })), 'By-object means');
}
if (data.labels_vs_truth) {
  const l = data.labels_vs_truth;
  root.appendChild(el('p', { class: 'note' },
    `Crowd labels against the noise-free judgement (the ceiling the labels allow): precision ${fmt(l.precision)}, recall ${fmt(l.recall)}, F1 ${fmt(l.f1)}.`));
}

// ROC and reliability: the test split (paper) or all test rows pooled over the splits (by-object).
const curves = data.classifiers.map((c) => (data.protocol === 'paper' ? c.test : c.pooled));
{
  const s = section('ROC curves', data.protocol === 'paper' ? 'test split' : 'test rows of every split, pooled');
  chart(s, {
    type: 'scatter',
    data: {
      datasets: [
        ...curves.map((b, i) => ({ label: names[i], data: b.roc.map(([x, y]) => ({ x, y })), showLine: true, pointRadius: 0, borderColor: palette[i] })),
        { label: 'chance', data: [{ x: 0, y: 0 }, { x: 1, y: 1 }], showLine: true, pointRadius: 0, borderDash: [4, 4], borderColor: '#aaa' },
      ],
    },
    options: { scales: { x: { min: 0, max: 1, title: { display: true, text: 'false-positive rate' } }, y: { min: 0, max: 1, title: { display: true, text: 'true-positive rate' } } } },
  }, 380);
  const r = section('Reliability (calibration)', 'observed share of good labels against the mean predicted probability, per bin of 0.1');
  chart(r, {
    type: 'scatter',
    data: {
      datasets: [
        ...curves.map((b, i) => ({ label: names[i], data: b.reliability.filter((q) => q.count > 0).map((q) => ({ x: q.mean_predicted, y: q.observed })), showLine: true, borderColor: palette[i], backgroundColor: palette[i] })),
        { label: 'perfect', data: [{ x: 0, y: 0 }, { x: 1, y: 1 }], showLine: true, pointRadius: 0, borderDash: [4, 4], borderColor: '#aaa' },
      ],
    },
    options: { scales: { x: { min: 0, max: 1, title: { display: true, text: 'mean predicted P(good)' } }, y: { min: 0, max: 1, title: { display: true, text: 'observed share good' } } } },
  }, 380);
}

if (data.analysis) {
  const a = data.analysis;
  const f = section(`Per-feature analysis (${a.classifier})`, 'each feature alone on the test split, and the drop in F1 when one test column is shuffled (permutation importance)');
  const feats = a.each_feature_alone.map((x) => x.feature);
  table(f, ['feature', 'alone: precision', 'alone: recall', 'alone: F1', 'alone: AUC', 'permutation F1 drop', 'permutation AUC drop'],
    a.each_feature_alone.map((x, i) => [x.feature, x.labels.precision, x.labels.recall, x.labels.f1, x.labels.auc ?? '–',
      a.permutation_importance.features[i].f1_drop, a.permutation_importance.features[i].auc_drop ?? '–']));
  chart(f, {
    type: 'bar',
    data: { labels: feats, datasets: [
      { label: 'F1, feature alone', data: a.each_feature_alone.map((x) => x.labels.f1), backgroundColor: palette[0] },
      { label: 'F1 drop when shuffled', data: a.permutation_importance.features.map((x) => x.f1_drop), backgroundColor: palette[1] },
    ] },
  });
  if (a.f5_by_class) {
    const d = a.f5_by_class;
    const s = section('Feature 5 by class (seed 000 Fig. 10)',
      `good: quartiles ${fmt(d.good.q1)} / ${fmt(d.good.median)} / ${fmt(d.good.q3)}, ${(100 * d.good['share_0_to_0.15']).toFixed(0)} % in [0, 0.15]; ` +
      `bad: quartiles ${fmt(d.bad.q1)} / ${fmt(d.bad.median)} / ${fmt(d.bad.q3)}, ${(100 * d.bad['share_0.4_to_1']).toFixed(0)} % in [0.4, 1] ` +
      '(the seed: 75 % of good in [0, 0.15], 75 % of bad in [0.4, 1]).');
    const bins = d.good.histogram.length;
    const labels = Array.from({ length: bins }, (_, i) => (-1 + (2 * (i + 0.5)) / bins).toFixed(2));
    const share = (h) => { const n = h.reduce((x, y) => x + y, 0) || 1; return h.map((v) => v / n); };
    chart(s, {
      type: 'bar',
      data: { labels, datasets: [
        { label: 'good', data: share(d.good.histogram), backgroundColor: palette[2] },
        { label: 'bad', data: share(d.bad.histogram), backgroundColor: palette[3] },
      ] },
      options: { scales: { x: { title: { display: true, text: 'f5 = g · n_c' } }, y: { title: { display: true, text: 'share of the class' } } } },
    });
  }
  const m = section('MLP precision by number of hidden layers (seed 000 Fig. 11)', 'each hidden layer has (attributes + classes) / 2 units; 500 epochs, learning rate 0.3, momentum 0.2');
  table(m, ['hidden layers', 'train precision', 'test precision', 'test F1'], a.mlp_hidden_layers.map((x) => [x.hidden_layers, x.train_precision, x.test_precision, x.test_f1]));
  chart(m, {
    type: 'line',
    data: { labels: a.mlp_hidden_layers.map((x) => x.hidden_layers), datasets: [
      { label: 'training precision', data: a.mlp_hidden_layers.map((x) => x.train_precision), borderColor: palette[0] },
      { label: 'test precision', data: a.mlp_hidden_layers.map((x) => x.test_precision), borderColor: palette[1] },
    ] },
    options: { scales: { y: { min: 0, max: 1 }, x: { title: { display: true, text: 'hidden layers' } } } },
  });
}
document.body.setAttribute('data-rendered', 'true');
