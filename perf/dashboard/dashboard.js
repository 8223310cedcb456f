// The mpshade perf dashboard: builds every chart and table from window.MPSHADE_PERF (data.js, written by
// `mpshade perf dashboard`) with Chart.js; reports/page/page_common.js checks that every chart drew something.
"use strict";
(function () {
  const data = window.MPSHADE_PERF;
  const precisions = ["rgba8", "fp16", "fp32"];
  const palette = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
                   "#bcbd22", "#17becf", "#393b79", "#637939"];
  const seriesPerChart = 8;
  const {element, format, table} = window.MpshadePage;
  function addChart(container, title, config, flagged) {
    window.MpshadePage.addChart(container, title, config, {flagged: flagged});
  }
  function transparent(colour) { return colour + "33"; }
  const runsById = new Map(data.runs.map((run) => [run.id, run]));
  function runLabel(id) {
    const run = runsById.get(id);
    return "#" + id + " " + (run ? run.commit.slice(0, 10) : "");
  }

  function nameParts(name) { return name.split("/"); }
  function groupBy(items, keyOf) {
    const groups = new Map();
    for (const item of items) {
      const key = keyOf(item);
      if (!groups.has(key)) groups.set(key, []);
      groups.get(key).push(item);
    }
    return groups;
  }
  // One chart per metric and name prefix: the prefix grows one name part at a time until a chart holds at
  // most seriesPerChart benchmarks.
  function chartGroups(series) {
    const result = [];
    function split(list, depth, metric) {
      const groups = groupBy(list, (s) => nameParts(s.benchmark).slice(0, depth).join("/"));
      for (const [prefix, members] of groups) {
        const deeper = members.some((s) => nameParts(s.benchmark).length > depth);
        if (members.length <= seriesPerChart || !deeper) {
          result.push({prefix: prefix, metric: metric, series: members});
        } else {
          split(members, depth + 1, metric);
        }
      }
    }
    for (const [metric, members] of groupBy(series, (s) => s.metric)) split(members, 1, metric);
    return result;
  }
  function shortName(name, prefix) {
    if (name === prefix) return name;
    return name.startsWith(prefix + "/") ? name.slice(prefix.length + 1) : name;
  }

  // Trend charts: x = the runs that have any series of the group; median line, min–max band, red regressions.
  function trendCharts(container, seriesList) {
    if (seriesList.length === 0) {
      container.appendChild(element("p", {}, "Nothing recorded yet."));
      return;
    }
    for (const group of chartGroups(seriesList)) {
      const runIds = [...new Set(group.series.flatMap((s) => s.points.map((p) => p[0])))].sort((a, b) => a - b);
      const datasets = [];
      let flagged = false;
      group.series.forEach((s, index) => {
        const colour = palette[index % palette.length];
        const byRun = new Map(s.points.map((p) => [p[0], p]));
        const value = (column) => runIds.map((id) => (byRun.has(id) ? byRun.get(id)[column] : null));
        const regressions = new Set(s.regressions);
        if (s.regressions.length > 0) flagged = true;
        const label = shortName(s.benchmark, group.prefix);
        datasets.push({label: label + " min", data: value(2), borderWidth: 0, pointRadius: 0, fill: false,
                       band: true, spanGaps: true});
        datasets.push({label: label + " max", data: value(3), borderWidth: 0, pointRadius: 0, fill: "-1",
                       backgroundColor: transparent(colour), band: true, spanGaps: true});
        datasets.push({label: label, data: value(1), borderColor: colour, backgroundColor: colour, spanGaps: true,
                       borderWidth: 1.5,
                       pointRadius: runIds.map((id) => (regressions.has(id) ? 6 : 2)),
                       pointBackgroundColor: runIds.map((id) => (regressions.has(id) ? "#d00" : colour))});
      });
      const direction = group.series[0].direction;
      const title = group.prefix + " — " + group.metric + (direction === "unknown" ? "" : " (" + direction + ")") +
                    (flagged ? " — REGRESSION" : "");
      addChart(container, title, {
        type: "line",
        data: {labels: runIds.map(runLabel), datasets: datasets},
        options: {plugins: {legend: {labels: {boxWidth: 10, filter: (item, chartData) =>
                                                 !chartData.datasets[item.datasetIndex].band}}}},
      }, flagged);
    }
  }

  // Rate metrics against precision, from each series' latest point.
  function precisionCharts(container) {
    const rows = [];
    for (const s of data.series) {
      if (s.kind !== "benchmark" || s.direction !== "higher is better" || s.points.length === 0) continue;
      const parts = nameParts(s.benchmark);
      const at = parts.findIndex((part) => precisions.includes(part));
      if (at < 1) continue;
      rows.push({family: parts[0], kind: parts.slice(1, at).join("/") || parts[0], precision: parts[at],
                 rest: parts.slice(at + 1).join("/"), metric: s.metric, value: s.points[s.points.length - 1][1]});
    }
    if (rows.length === 0) {
      container.appendChild(element("p", {}, "No recorded benchmark has a precision in its name yet."));
      return;
    }
    for (const [key, members] of groupBy(rows, (r) => r.family + "\u0000" + r.rest + "\u0000" + r.metric)) {
      const [family, rest, metric] = key.split("\u0000");
      const kinds = [...new Set(members.map((r) => r.kind))];
      const datasets = kinds.map((kind, index) => {
        const colour = palette[index % palette.length];
        const byPrecision = new Map(members.filter((r) => r.kind === kind).map((r) => [r.precision, r.value]));
        return {label: kind, data: precisions.map((p) => (byPrecision.has(p) ? byPrecision.get(p) : null)),
                borderColor: colour, backgroundColor: colour, pointRadius: 3, borderWidth: 1.5};
      });
      addChart(container, family + (rest ? " " + rest : "") + " — " + metric + " against precision",
               {type: "line", data: {labels: precisions, datasets: datasets},
                options: {plugins: {legend: {labels: {boxWidth: 10}}}}}, false);
    }
  }

  function checkSection() {
    const body = document.getElementById("check-body");
    const check = data.latest_check;
    const pre = element("pre", {class: "check"});
    for (const line of check.text.split("\n")) {
      const span = element("span", line.startsWith("REGRESSION") ? {class: "regression"} : {}, line + "\n");
      pre.appendChild(span);
    }
    body.appendChild(pre);
    if (check.regressions.length > 0) {
      body.appendChild(table(["benchmark", "metric", "old median", "new median", "change", "p"],
                             check.regressions.map((r) => [r.benchmark, r.metric, r.old_median, r.new_median,
                                                           (r.change * 100).toFixed(1) + "%", r.p]),
                             () => "regression"));
    }
  }

  function passCountSection() {
    const counts = data.pass_counts;
    const container = document.getElementById("passcount-charts");
    if (counts.totals.length === 0) {
      document.getElementById("passcount-table").appendChild(element("p", {}, "No pass counts recorded yet."));
      return;
    }
    const runIds = [...new Set(counts.totals.map((t) => t.run))].sort((a, b) => a - b);
    const datasets = precisions.map((precision, index) => {
      const byRun = new Map(counts.totals.filter((t) => t.precision === precision).map((t) => [t.run, t.passes]));
      return {label: precision, data: runIds.map((id) => (byRun.has(id) ? byRun.get(id) : null)),
              borderColor: palette[index], backgroundColor: palette[index], pointRadius: 3, spanGaps: true};
    }).filter((d) => d.data.some((v) => v !== null));
    addChart(container, "total passes over the corpus, per precision", {type: "line",
             data: {labels: runIds.map(runLabel), datasets: datasets}}, false);
    const rows = counts.rows.map((r) => [r.test, r.target, r.precision, r.passes,
                                         r.delta === null ? "new" : (r.delta > 0 ? "+" : "") + r.delta,
                                         r.changed_run ? runLabel(r.changed_run) : ""]);
    const wrapper = element("div", {class: "scroll"});
    const changed = counts.rows.filter((r) => r.delta !== 0).length;
    document.getElementById("passcount-table").appendChild(element("p", {},
        counts.rows.length + " counts in run #" + counts.run + "; " + changed +
        " differ from the run before (listed first, then the counts changed in earlier runs); 'count since' is " +
        "the run from which the count holds."));
    wrapper.appendChild(table(["test", "target", "precision", "passes", "Δ vs previous run", "count since"], rows,
                              (index) => (counts.rows[index].delta > 0 ? "regression"
                                          : counts.rows[index].delta < 0 ? "improvement" : "")));
    document.getElementById("passcount-table").appendChild(wrapper);
  }

  function runsSection() {
    document.getElementById("runs-table").appendChild(table(
        ["run", "commit", "date (UTC)", "machine", "build", "files"],
        data.runs.slice().reverse().map((r) => ["#" + r.id, r.commit, r.date, r.machine, r.build, r.files])));
  }

  window.MpshadePage.run(() => {
    document.getElementById("generated").textContent =
        "Generated " + data.generated + " from " + data.database + ": " + data.runs.length + " run(s).";
    checkSection();
    precisionCharts(document.getElementById("precision-charts"));
    trendCharts(document.getElementById("trend-charts"), data.series.filter((s) => s.kind === "benchmark"));
    trendCharts(document.getElementById("summary-charts"), data.series.filter((s) => s.kind === "summary"));
    passCountSection();
    runsSection();
  });
})();
