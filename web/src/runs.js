// The runs list: status, algorithm, scene, energy, volume; open a run in the view; select
// several and overlay their explored-volume-against-energy curves; download links.

import * as api from './api.js';
import { OverlayChart } from './charts.js';
import { el, fmt, kEnergyUnit, message } from './ui.js';

export class RunsPanel {
  constructor(app, root, { onOpen }) {
    this.app = app;
    this.root = root;
    this.onOpen = onOpen;
    this.selected = new Set();
  }

  async refresh() {
    this.msg = this.msg || message('bad');
    const body = el('tbody');
    const table = el('table', { class: 'runs' },
      el('thead', {}, el('tr', {}, el('th'), el('th', {}, 'status'), el('th', {}, 'algorithm · scene'),
                                  el('th', { class: 'num', title: `energy spent [${kEnergyUnit}]` }, 'energy'),
                                  el('th', { class: 'num', title: 'explored volume [m³]' }, 'm³'))), body);
    const compare = el('button', { class: 'primary', onclick: () => this.compare() }, 'Compare selected');
    this.links = el('div', { class: 'links' });
    this.root.replaceChildren(el('h3', {}, 'Runs'),
      el('button', { class: 'small', onclick: () => this.refresh() }, 'Refresh'), this.msg, table,
      el('p', { class: 'doc' }, 'Click a row to open the run; tick several to compare their curves.'), compare, this.links);
    let list;
    try {
      list = (await api.runs({ limit: 100 })).runs;
    } catch (e) {
      this.msg.show(e.message);
      return;
    }
    this.msg.show('');
    this.runs = new Map(list.map((r) => [r.id, r]));
    if (!list.length) body.append(el('tr', {}, el('td', { colspan: '5' }, 'No runs yet: start one in Explore.')));
    for (const r of list) {
      const box = el('input', { type: 'checkbox', checked: this.selected.has(r.id), onclick: (e) => e.stopPropagation(),
                                onchange: (e) => (e.target.checked ? this.selected.add(r.id) : this.selected.delete(r.id)) });
      body.append(el('tr', { 'data-run': r.id, 'data-status': r.status, title: `${r.label || r.id}: click to open`,
                             onclick: () => this.open(r) },
        el('td', {}, box), el('td', {}, r.status, r.stopReason ? el('small', { class: 'reason' }, r.stopReason.replace(/_/g, '_\u200b')) : null),
        // Zero-width spaces after underscores let long algorithm names wrap there.
        el('td', {}, r.label ? el('div', {}, r.label) : null, `${r.algorithm.replace(/_/g, '_\u200b')} · ${r.scene}`),
        el('td', { class: 'num' }, fmt(r.metrics.energy)), el('td', { class: 'num' }, fmt(r.metrics.explored))));
    }
  }

  open(r) {
    for (const tr of this.root.querySelectorAll('tr[data-run]')) tr.classList.toggle('open', tr.dataset.run === r.id);
    this.links.replaceChildren(el('strong', {}, `${r.id}: `),
      ...api.downloads(r.id).map((d) => el('a', { href: d.href, download: d.file }, d.label)));
    this.onOpen(r);
  }

  async compare() {
    const ids = [...this.selected];
    if (ids.length < 1) {
      this.msg.show('Tick at least one run to compare.', 'info');
      return;
    }
    let traces;
    try {
      traces = await Promise.all(ids.map((id) => api.trace(id)));
    } catch (e) {
      this.msg.show(e.message);
      return;
    }
    this.msg.show('');
    this.app.charts.replaceChildren();
    const chart = new OverlayChart(this.app.charts, { title: 'Explored volume against energy', x: `energy [${kEnergyUnit}]`,
                                                      y: 'explored [m³]' });
    const label = (id) => {
      const r = this.runs.get(id);
      return `${r.label || id} (${r.algorithm}, ${r.scene})`;
    };
    chart.set(ids.map((id, i) => ({ label: label(id), x: traces[i].energy, y: traces[i].explored })));
    const time = new OverlayChart(this.app.charts, { title: 'Energy spent against time', x: 't [s]', y: `energy [${kEnergyUnit}]` });
    time.set(ids.map((id, i) => ({ label: label(id), x: traces[i].t, y: traces[i].energy })));
  }
}
