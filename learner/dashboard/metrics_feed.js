// The run's metrics.csv as rows, fetched incrementally: the first poll reads the file from
// byte 0 (in 1 MiB pieces, the server's limit), each later poll only the rows written since
// (GET metrics.csv?from=BYTE answers whole lines and X-Next-Offset). A page opened late so
// still charts the run from iteration 0.
"use strict";

function MetricsFeed() {
  this.offset = 0;
  this.columns = null;  // the header's names
  this.rows = [];       // one object per row, numbers (NaN where empty)
}

MetricsFeed.prototype.addLines = function (text) {
  const lines = text.split("\n");
  for (const line of lines) {
    if (line === "") continue;
    const cells = line.split(",");
    if (this.columns === null) {
      this.columns = cells;
      continue;
    }
    const row = {};
    this.columns.forEach((name, i) => {
      row[name] = i < cells.length && cells[i] !== "" ? Number(cells[i]) : NaN;
    });
    this.rows.push(row);
  }
};

// Fetches what is new; resolves to true when rows were added. A 404 (no row written yet)
// adds nothing.
MetricsFeed.prototype.poll = async function () {
  let added = false;
  for (let piece = 0; piece < 64; ++piece) {
    const response = await fetch("metrics.csv?from=" + this.offset, { cache: "no-store" });
    if (response.status === 404) return added;
    if (!response.ok) throw new Error("metrics.csv: HTTP " + response.status);
    const text = await response.text();
    const next = Number(response.headers.get("X-Next-Offset"));
    const size = Number(response.headers.get("X-File-Size"));
    if (next < this.offset) {  // the file was replaced: start again
      this.offset = 0;
      this.columns = null;
      this.rows = [];
      continue;
    }
    if (text.length > 0) {
      this.addLines(text);
      added = true;
    }
    this.offset = next;
    if (text.length === 0 || next >= size) return added;
  }
  return added;
};
