// The mpshade sweep report: builds every chart and table from window.MPSHADE_SWEEP (data.js, written by
// `mpshade sweep`) with Chart.js; page_common.js checks that every chart drew something.
"use strict";
(function () {
  const data = window.MPSHADE_SWEEP;
  const precisions = ["rgba8", "fp16", "fp32"];
  const colours = {rgba8: "#d62728", fp16: "#ff7f0e", fp32: "#1f77b4"};
  const {element, format, addChart, table} = window.MpshadePage;
  // Whole percents, one decimal below 10 % (so that 10 of 2157 does not read as 0 %).
  function percent(part, whole) {
    if (!(whole > 0)) return "–";
    const value = 100 * part / whole;
    return value.toFixed(Math.abs(value) < 10 && value !== 0 ? 1 : 0) + " %";
  }
  // Points that ran (not folded) with finite error and time.
  function plotted(point) {
    return point.rendered && !point.folded_into && point.flip_mean !== null && point.time_ms !== null;
  }
  function scatterOptions(xTitle, yTitle, xLogarithmic) {
    return {
      plugins: {legend: {position: "bottom"}, tooltip: {callbacks: {label: (item) => item.raw.label || ""}}},
      scales: {x: {type: xLogarithmic ? "logarithmic" : "linear", title: {display: true, text: xTitle}},
               y: {title: {display: true, text: yTitle}, beginAtZero: true}},
    };
  }

  function provenance() {
    const p = data.provenance;
    const rows = [["command", p.command], ["version", p.version], ["commit", p.commit], ["machine", p.machine],
                  ["GL", p.gl_renderer], ["started (UTC)", p.started], ["run time", format(p.wall_seconds) + " s"],
                  ["load average at the end", p.load_average], ["budget", data.budget]];
    for (const [name, value] of Object.entries(p.options)) rows.push(["option " + name, JSON.stringify(value)]);
    document.getElementById("provenance-body").appendChild(table(["", ""], rows));
  }

  function advice() {
    document.getElementById("advice-explain").textContent =
        "Adequate: meets " + data.budget + " (a declared divergence is not adequate under the tests' own bounds). " +
        "Cheapest: the fastest adequate configuration by median warm-frame time; among those within " +
        (data.time_tolerance >= 1e6 ? "any factor (timings ignored)" : percent(data.time_tolerance, 1)) + " of it, the " +
        "lowest precision, then the fewest passes, then the least memory. Saved: summed time and memory " +
        "(texture variables, tables and the colour framebuffer) of each test's choice against its first fp32 " +
        "configuration.";
    const rows = data.categories.map((c) => [
      c.category, c.tests, c.rgba8 + " (" + percent(c.rgba8, c.tests) + ")", c.fp16 + " (" + percent(c.fp16, c.tests) + ")",
      c.fp32 + " (" + percent(c.fp32, c.tests) + ")", c.without_adequate + " (" + percent(c.without_adequate, c.tests) + ")",
      percent(c.fp32_ms - c.chosen_ms, c.fp32_ms), percent(c.fp32_bytes - c.chosen_bytes, c.fp32_bytes)]);
    document.getElementById("advice-table").appendChild(table(
        ["category", "tests", "rgba8", "fp16", "fp32", "none adequate", "time saved vs fp32", "memory saved vs fp32"],
        rows));
    // A sweep over several targets: the same choice counted by its target.
    const targets = data.targets || [];
    if (targets.length > 1) {
      const heading = document.createElement("h3");
      heading.textContent = "Cheapest adequate target";
      document.getElementById("advice-table").appendChild(heading);
      const targetRows = data.categories.map((c) => [c.category, c.tests].concat(
          targets.map((t) => { const n = (c.targets || {})[t] || 0; return n + " (" + percent(n, c.tests) + ")"; }),
          [c.without_adequate + " (" + percent(c.without_adequate, c.tests) + ")"]));
      const targetTable = table(["category", "tests"].concat(targets, ["none adequate"]), targetRows);
      targetTable.id = "advice-target-table";
      document.getElementById("advice-table").appendChild(targetTable);
    }
    const categories = data.categories.filter((c) => c.category !== "(all)");
    const datasets = precisions.map((p) => ({label: p, backgroundColor: colours[p],
                                             data: categories.map((c) => c.tests ? 100 * c[p] / c.tests : 0)}));
    datasets.push({label: "none adequate", backgroundColor: "#999",
                   data: categories.map((c) => c.tests ? 100 * c.without_adequate / c.tests : 0)});
    addChart(document.getElementById("advice-charts"), "Share of tests by cheapest adequate precision (%)",
             {type: "bar", data: {labels: categories.map((c) => c.category), datasets: datasets},
              options: {scales: {x: {stacked: true}, y: {stacked: true, max: 100}},
                        plugins: {legend: {position: "bottom"}}}}, {width: 700, height: 300});
  }

  function scatterByCategory() {
    const container = document.getElementById("scatter-charts");
    const byCategory = new Map();
    for (const test of data.tests) {
      if (!byCategory.has(test.category)) byCategory.set(test.category, []);
      byCategory.get(test.category).push(test);
    }
    for (const [category, tests] of byCategory) {
      const datasets = precisions.map((p) => ({label: p, backgroundColor: colours[p] + "99", pointRadius: 2, data: []}));
      const front = {label: "on its test's Pareto front", borderColor: "#000", backgroundColor: "#0000",
                     pointRadius: 4, pointBorderWidth: 1, data: []};
      for (const test of tests) {
        test.points.forEach((point, index) => {
          if (!plotted(point)) return;
          const xy = {x: Math.max(point.time_ms, 1e-3), y: point.flip_mean, label: test.test + " " + point.label};
          datasets[precisions.indexOf(point.precision)].data.push(xy);
          if (test.pareto.includes(index)) front.data.push(xy);
        });
      }
      const used = datasets.filter((d) => d.data.length > 0);
      if (used.length === 0) continue;
      addChart(container, category + ": FLIP mean against warm-frame time (" + tests.length + " tests)",
               {type: "scatter", data: {datasets: [front].concat(used)},
                options: scatterOptions("median warm frame (ms)", "FLIP mean", true)}, {height: 260});
    }
  }

  let testChart = null;
  function testScatter(test) {
    const datasets = precisions.map((p) => ({label: p, backgroundColor: colours[p], pointRadius: 4, data: []}));
    test.points.forEach((point) => {
      if (!plotted(point)) return;
      datasets[precisions.indexOf(point.precision)].data.push(
          {x: Math.max(point.time_ms, 1e-3), y: point.flip_mean, label: point.label});
    });
    const front = {label: "Pareto front", type: "line", borderColor: "#000", backgroundColor: "#000",
                   pointRadius: 0, showLine: true, fill: false, data: test.pareto.map((i) => ({
                     x: Math.max(test.points[i].time_ms, 1e-3), y: test.points[i].flip_mean, label: test.points[i].label}))};
    const config = {type: "scatter", data: {datasets: [front].concat(datasets.filter((d) => d.data.length))},
                    options: scatterOptions("median warm frame (ms)", "FLIP mean", false)};
    if (!testChart) {
      testChart = addChart(document.getElementById("test-chart"), "One test: its configurations and Pareto front",
                           config, {width: 700, height: 320});
    } else {
      testChart.data = config.data;
      testChart.update();
    }
  }
  function testSelector() {
    const select = document.getElementById("test-select");
    const withPoints = data.tests.filter((t) => t.points.some(plotted));
    for (const test of withPoints) select.appendChild(element("option", {value: test.test}, test.test));
    if (withPoints.length === 0) return;
    const first = data.gallery.length ? data.gallery[0].test : withPoints[0].test;
    select.value = first;
    select.addEventListener("change", () => testScatter(data.tests.find((t) => t.test === select.value)));
    testScatter(data.tests.find((t) => t.test === first));
  }

  function passCharts() {
    const datasets = precisions.map((p) => ({label: p, backgroundColor: colours[p] + "88", pointRadius: 2, data: []}));
    for (const test of data.tests)
      for (const point of test.points)
        if (plotted(point))
          datasets[precisions.indexOf(point.precision)].data.push(
              {x: Math.max(point.passes, 1), y: point.flip_mean, label: test.test + " " + point.label});
    addChart(document.getElementById("pass-charts"), "FLIP mean against passes (every test × configuration)",
             {type: "scatter", data: {datasets: datasets.filter((d) => d.data.length)},
              options: scatterOptions("passes", "FLIP mean", true)}, {width: 700, height: 320});
  }

  function image(path) {
    if (!path) return element("span", {}, "(no image)");
    return element("img", {class: "case", src: path, alt: path});
  }
  function worst() {
    const rows = data.gallery.map((entry) => [
      entry.test, entry.label, entry.status, entry.flip_mean, entry.max_abs, image(entry.reference),
      image(entry.result), image(entry.heatmap)]);
    document.getElementById("worst-table").appendChild(
        table(["test", "configuration", "status", "FLIP mean", "max abs", "reference", "result", "FLIP heatmap"], rows));
  }

  function extremes() {
    const rows = data.extremes.map((row) => [row.name].concat(row.values.map((v) => (
      {text: v.measured + "  (IEEE/GL: " + v.expected + ")", class: v.same ? "good" : "differs"}))));
    document.getElementById("extremes-table").appendChild(
        table(["value written → read back"].concat(precisions.map((p) => p + " measured (expected)")), rows));
    const tests = data.tests.filter((t) => t.category === "extremes");
    if (tests.length === 0) return;
    const labels = [];
    for (const test of tests)
      for (const point of test.points)
        if (!labels.includes(point.label)) labels.push(point.label);
    const testRows = tests.map((test) => [test.test].concat(labels.map((label) => {
      const point = test.points.find((p) => p.label === label);
      if (!point) return "";
      const nonFinite = point.result_nan + point.result_inf;
      return {text: point.status + (point.rendered ? ", max abs " + format(point.max_abs) +
                                    (nonFinite ? ", " + point.result_nan + " NaN / " + point.result_inf + " Inf px" : "")
                                                 : ""),
              class: point.adequate ? "good" : "differs"};
    })));
    const holder = document.getElementById("extremes-tests");
    holder.appendChild(element("h3", {}, "The extremes category (" + tests.length + " tests)"));
    const scroll = element("div", {class: "scroll"});
    scroll.appendChild(table(["test"].concat(labels), testRows));
    holder.appendChild(scroll);
  }

  function choices() {
    const rows = data.tests.map((test) => {
      const chosen = test.cheapest !== null ? test.points[test.cheapest] : null;
      const fp32 = test.fp32 !== null ? test.points[test.fp32] : null;
      return [test.test, chosen ? chosen.label : "none adequate", chosen ? chosen.flip_mean : "",
              chosen ? chosen.time_ms : "", chosen ? chosen.passes : "", chosen ? chosen.pixels_filled / 1e6 : "",
              chosen ? chosen.memory_bytes : "", fp32 ? fp32.time_ms : "", fp32 ? fp32.memory_bytes : "",
              test.pareto.map((i) => test.points[i].label).join("; ")];
    });
    document.getElementById("choices-table").appendChild(table(
        ["test", "cheapest adequate", "its FLIP mean", "its time (ms)", "passes", "MPix filled", "memory (bytes)",
         "fp32 time (ms)", "fp32 memory (bytes)", "Pareto front"], rows));
  }

  window.MpshadePage.run(() => {
    provenance();
    advice();
    scatterByCategory();
    testSelector();
    passCharts();
    worst();
    extremes();
    choices();
  });
})();
