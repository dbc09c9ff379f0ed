// Entry point: the tabs, the server status line and the three panels.

import './style.css';

import * as api from './api.js';
import { App } from './app.js';
import { ExplorePanel } from './explore.js';
import { PlanPanel } from './playground.js';
import { RunsPanel } from './runs.js';

const app = new App();
const status = document.getElementById('server-status');
const panels = { explore: document.getElementById('panel-explore'), runs: document.getElementById('panel-runs'),
                 plan: document.getElementById('panel-plan') };

const explore = new ExplorePanel(app, panels.explore, { onRunStarted: () => {} });
const runs = new RunsPanel(app, panels.runs, {
  onOpen: (r) => explore.watch(r),
});
const plan = new PlanPanel(app, panels.plan);
let current = 'explore';

async function selectTab(name) {
  current = name;
  for (const b of document.querySelectorAll('[data-tab]')) b.setAttribute('aria-selected', String(b.dataset.tab === name));
  for (const [k, p] of Object.entries(panels)) p.hidden = k !== name;
  if (name === 'runs') await runs.refresh();
  if (name === 'plan') {
    if (!plan.sceneSel) await plan.init(explore.scenes || []);
    await plan.show();
  }
  if (name === 'explore') {
    if (explore.live && !explore.live.closed) return;
    if (explore.live) await explore.watch(explore.live.run);
    else await explore.preview();
  }
}

for (const b of document.querySelectorAll('[data-tab]')) b.addEventListener('click', () => selectTab(b.dataset.tab));

api.health().then((h) => {
  status.textContent = `server ${h.version || ''} ${h.status || 'ok'}`.replace(/\s+/g, ' ').trim();
}).catch((e) => {
  status.textContent = e.offline ? 'server not reachable' : e.message;
});

explore.init().then(() => {
  window.tauex = { app, explore, runs, plan, current: () => current };
});
