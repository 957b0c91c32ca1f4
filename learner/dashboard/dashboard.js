// The page's loop: every second, /status.json into the figures and tables, metrics.csv's new
// rows into the charts; config.yaml once. A failed fetch is shown among the errors and the
// next second tries again.
"use strict";

const POLL_MS = 1000;
const feed = new MetricsFeed();
let configShown = false;

function lastValue(rows, key) {
  for (let i = rows.length - 1; i >= 0; --i)
    if (isFinite(rows[i][key])) return rows[i][key];
  return NaN;
}

function drawCharts() {
  const rows = feed.rows;
  drawLineChart(document.getElementById("chart-steps"), rows,
    [{ key: "steps_per_sec", label: "env steps/s", color: "#4e79a7" }], null);
  drawLineChart(document.getElementById("chart-success"), rows,
    [{ key: "success_rate", label: "training", color: "#4e79a7" },
     { key: "eval_success_rate", label: "periodic check", color: "#e15759" }], [0, 1]);
  drawLineChart(document.getElementById("chart-return"), rows,
    [{ key: "mean_return", label: "mean return", color: "#59a14f" }], null);
  const check = lastValue(rows, "eval_success_rate");
  setText("eval-success", isFinite(check) ? formatNumber(check, 3) : "(none yet)");
}

async function showConfig() {
  const response = await fetch("config.yaml", { cache: "no-store" });
  if (!response.ok) return;
  setText("config", await response.text());
  configShown = true;
}

async function tick() {
  const pageErrors = [];
  let status = null;
  try {
    const response = await fetch("status.json", { cache: "no-store" });
    if (!response.ok) throw new Error("status.json: HTTP " + response.status);
    status = await response.json();
    renderStatus(status);
    setText("updated", "updated " + new Date().toLocaleTimeString());
  } catch (e) {
    pageErrors.push("the learner does not answer: " + e.message);
    const state = document.getElementById("state");
    state.textContent = "offline";
    state.className = "pill offline";
  }
  try {
    if (await feed.poll() || !document.querySelector("#chart-steps *")) drawCharts();
    if (!configShown) await showConfig();
  } catch (e) {
    pageErrors.push(e.message);
  }
  renderErrors(status, pageErrors);
  setTimeout(tick, POLL_MS);
}

tick();
