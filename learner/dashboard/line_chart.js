// A small d3 (v3, Debian's libjs-d3) line chart: one or more series of rows against env
// steps, redrawn whole on each update (a few thousand points at most per second).
"use strict";

// svg: the <svg> element; rows: MetricsFeed rows; series: [{key, label, color}];
// yDomain: [lo, hi] or null to fit the data.
function drawLineChart(svg, rows, series, yDomain) {
  const width = svg.clientWidth || 380, height = svg.clientHeight || 170;
  const margin = { top: 10, right: 12, bottom: 22, left: 48 };
  const root = d3.select(svg);
  root.selectAll("*").remove();
  const plot = root.append("g").attr("transform", "translate(" + margin.left + "," + margin.top + ")");
  const w = width - margin.left - margin.right, h = height - margin.top - margin.bottom;
  const points = series.map(s => rows.filter(r => isFinite(r.env_steps) && isFinite(r[s.key])));
  const all = [].concat.apply([], points);
  const x = d3.scale.linear().range([0, w])
    .domain(all.length ? d3.extent(all, r => r.env_steps) : [0, 1]);
  let lo = 0, hi = 1;
  if (yDomain) {
    lo = yDomain[0]; hi = yDomain[1];
  } else if (all.length) {
    lo = d3.min(series.map((s, i) => d3.min(points[i], r => r[s.key])));
    hi = d3.max(series.map((s, i) => d3.max(points[i], r => r[s.key])));
    if (lo === hi) { lo -= 1; hi += 1; }
  }
  const y = d3.scale.linear().range([h, 0]).domain([lo, hi]).nice();
  plot.append("g").attr("class", "axis").attr("transform", "translate(0," + h + ")")
    .call(d3.svg.axis().scale(x).orient("bottom").ticks(5).tickFormat(d3.format(".2s")));
  plot.append("g").attr("class", "axis").call(d3.svg.axis().scale(y).orient("left").ticks(5));
  series.forEach((s, i) => {
    const line = d3.svg.line().x(r => x(r.env_steps)).y(r => y(r[s.key]));
    plot.append("path").attr("class", "line").attr("d", line(points[i]) || "").style("stroke", s.color);
    plot.append("text").attr("class", "series-label").attr("x", 6).attr("y", 12 + 13 * i)
      .style("fill", s.color).text(s.label);
  });
  if (!all.length)
    plot.append("text").attr("x", w / 2).attr("y", h / 2).attr("text-anchor", "middle")
      .attr("class", "series-label").text("no rows in metrics.csv yet");
}
