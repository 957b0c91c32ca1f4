// Puts one status report (/status.json: the status socket's object) into the page: the
// figures, the iteration's split, the workers table, the run's facts and its errors. Every
// value goes in through textContent: host names and error texts come from peers and files,
// and are never parsed as HTML.
"use strict";

function setText(id, text) {
  document.getElementById(id).textContent = text;
}

function formatNumber(x, digits) {
  if (x === undefined || x === null || !isFinite(x)) return "-";
  return Number(x).toLocaleString("en-US", { maximumFractionDigits: digits || 0 });
}

function appendCell(tr, text) {
  const td = document.createElement("td");
  td.textContent = text;
  tr.appendChild(td);
  return td;
}

function renderWorkers(workers) {
  const tbody = document.querySelector("#workers tbody");
  const rows = [];
  for (const w of workers) {
    const tr = document.createElement("tr");
    tr.dataset.workerId = String(w.id);
    tr.className = !w.alive ? "dead" : w.lagging ? "lagging" : "alive";
    appendCell(tr, String(w.id));
    appendCell(tr, w.host).className = "host";
    appendCell(tr, w.role);
    appendCell(tr, w.alive ? "yes" : "no (dead)").className = "alive-cell";
    appendCell(tr, w.lagging ? "yes (" + w.missed_barriers + " missed)" : "no");
    appendCell(tr, formatNumber(w.env_steps));
    appendCell(tr, formatNumber(w.last_heartbeat_ms));
    appendCell(tr, w.rss_mib > 0 ? formatNumber(w.rss_mib, 1) : "-");
    appendCell(tr, formatNumber(w.rollouts_dropped));
    rows.push(tr);
  }
  tbody.replaceChildren(...rows);
}

const PHASES = [
  ["collect", "workers stepping"],
  ["transfer", "transfers and decoding (wait - collect)"],
  ["update", "A2C update"],
  ["publish", "weights publish"],
];

function renderIteration(t) {
  const us = {
    collect: t.collect || 0,
    transfer: Math.max(0, (t.waiting || 0) - (t.collect || 0)),
    update: t.update || 0,
    publish: t.publish || 0,
  };
  const total = us.collect + us.transfer + us.update + us.publish;
  const bar = document.getElementById("iteration-bar");
  const legend = document.getElementById("iteration-legend");
  const parts = [], keys = [];
  for (const [phase, label] of PHASES) {
    const part = document.createElement("div");
    part.className = "phase-" + phase;
    part.style.width = total > 0 ? (100 * us[phase] / total) + "%" : "0";
    parts.push(part);
    const key = document.createElement("span");
    const swatch = document.createElement("i");
    swatch.className = "phase-" + phase;
    key.appendChild(swatch);
    key.appendChild(document.createTextNode(label + ": " + formatNumber(us[phase]) + " us"));
    keys.push(key);
  }
  const summary = document.createElement("span");
  summary.id = "iteration-summary";
  summary.textContent = "waiting for rollouts " + formatNumber(t.waiting) + " us (of which " +
    "workers stepping " + formatNumber(t.collect) + " us), update " + formatNumber(t.update) +
    " us, publish " + formatNumber(t.publish) + " us";
  keys.push(document.createElement("br"), summary);
  bar.replaceChildren(...parts);
  legend.replaceChildren(...keys);
}

function renderRunInfo(s) {
  const facts = [
    ["run directory", s.run_dir],
    ["last checkpoint", s.last_checkpoint || "(none yet)"],
    ["policy version", String(s.policy_version)],
    ["episodes", formatNumber(s.episodes)],
    ["uptime", formatNumber(s.uptime_s) + " s"],
    ["learner RSS", formatNumber(s.rss_mib, 1) + " MiB"],
    ["bad messages", formatNumber(s.bad_messages)],
    ["security", s.security && s.security.enabled ? "CURVE on" : "off"],
    ["build", s.build],
  ];
  const items = [];
  for (const [name, value] of facts) {
    const dt = document.createElement("dt");
    dt.textContent = name;
    const dd = document.createElement("dd");
    dd.textContent = value === undefined ? "" : value;
    items.push(dt, dd);
  }
  document.getElementById("run-info").replaceChildren(...items);
}

// The errors the report carries, and the page's own (a failed fetch).
function renderErrors(s, pageErrors) {
  const errors = [];
  if (s && s.last_checkpoint_error) errors.push("checkpoint: " + s.last_checkpoint_error);
  if (s && s.last_metrics_error) errors.push("metrics.csv: " + s.last_metrics_error);
  if (s && s.skipped_updates > 0) errors.push("A2C updates skipped (non-finite): " + s.skipped_updates);
  if (s && s.bad_messages > 0) errors.push("bad messages dropped: " + s.bad_messages);
  if (s && s.security && s.security.refused > 0) errors.push("connections refused by security: " + s.security.refused);
  for (const e of pageErrors) errors.push(e);
  const list = document.getElementById("errors");
  if (!errors.length) {
    const li = document.createElement("li");
    li.className = "muted";
    li.textContent = "none";
    list.replaceChildren(li);
    return;
  }
  list.replaceChildren(...errors.map(text => {
    const li = document.createElement("li");
    li.textContent = text;
    return li;
  }));
}

function renderStatus(s) {
  const state = document.getElementById("state");
  state.textContent = s.state;
  state.className = "pill " + s.state;
  setText("run-dir", s.run_dir);
  setText("steps-per-sec", formatNumber(s.steps_per_sec));
  setText("env-steps", formatNumber(s.env_steps));
  document.getElementById("env-steps").dataset.value = String(s.env_steps);
  setText("iteration", formatNumber(s.iteration));
  setText("success-rate", formatNumber(s.success_rate, 3));
  setText("mean-return", formatNumber(s.mean_return, 2));
  setText("workers-alive", s.workers_alive + " of " + s.workers.length);
  renderIteration(s.iteration_us || {});
  renderWorkers(s.workers || []);
  renderRunInfo(s);
}
