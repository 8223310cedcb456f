// What mpshade's static pages (the perf dashboard, the sweep report) share: errors and console.error calls
// caught, DOM and number helpers, charts in cards, and the self-check that runs once the page is built: every
// chart must have painted something, and the outcome goes into #status (data-state ok/failed, data-charts,
// data-drawn, data-errors), which the headless Chromium tests read (conformance/unit/cli/page_in_chromium.sh).
"use strict";
window.MpshadePage = (function () {
  const errors = [];
  window.addEventListener("error", (event) => errors.push(String(event.message)));
  const consoleError = console.error;
  console.error = (...parts) => {
    errors.push(parts.map(String).join(" "));
    consoleError.apply(console, parts);
  };
  const charts = [];
  Chart.defaults.animation = false;
  Chart.defaults.font.size = 10;

  function element(tag, attributes, text) {
    const node = document.createElement(tag);
    for (const [name, value] of Object.entries(attributes || {})) node.setAttribute(name, value);
    if (text !== undefined) node.textContent = text;
    return node;
  }
  function format(value) {
    if (value === null || value === undefined) return "";
    if (typeof value !== "number") return String(value);
    const magnitude = Math.abs(value);
    if (value === 0 || (magnitude >= 1e-3 && magnitude < 1e7)) return Number(value.toPrecision(4)).toString();
    return value.toExponential(3);
  }
  // A table: a cell is a DOM node, {text, class}, a number (right-aligned, formatted) or text.
  function table(headers, rows, rowClass) {
    const node = element("table");
    const head = element("tr");
    for (const header of headers) head.appendChild(element("th", {}, header));
    node.appendChild(head);
    rows.forEach((row, index) => {
      const line = element("tr", rowClass ? {class: rowClass(index)} : {});
      for (const cell of row) {
        if (cell instanceof Node) {
          const td = element("td");
          td.appendChild(cell);
          line.appendChild(td);
        } else if (cell && typeof cell === "object" && "text" in cell) {
          line.appendChild(element("td", {class: cell.class || ""}, cell.text));
        } else {
          line.appendChild(element("td", typeof cell === "number" ? {class: "number"} : {}, format(cell)));
        }
      }
      node.appendChild(line);
    });
    return node;
  }
  // A chart in a card of `container` (options: flagged, a red border; width and height of the canvas).
  function addChart(container, title, config, options) {
    const settings = Object.assign({flagged: false, width: 460, height: 240}, options || {});
    const card = element("div", {class: "chart" + (settings.flagged ? " flagged" : "")});
    card.appendChild(element("h3", {}, title));
    const canvas = element("canvas", {width: String(settings.width), height: String(settings.height)});
    card.appendChild(canvas);
    container.appendChild(card);
    config.options = Object.assign({responsive: false, animation: false}, config.options || {});
    const chart = new Chart(canvas, config);
    charts.push({canvas: canvas, chart: chart, title: title});
    return chart;
  }
  function finish() {
    let drawn = 0;
    for (const entry of charts) {
      const context = entry.canvas.getContext("2d");
      const pixels = context.getImageData(0, 0, entry.canvas.width, entry.canvas.height).data;
      let painted = false;
      for (let i = 3; i < pixels.length; i += 4) {
        if (pixels[i] !== 0) { painted = true; break; }
      }
      if (painted) drawn++;
      else errors.push("chart not drawn: " + entry.title);
    }
    const status = document.getElementById("status");
    status.dataset.charts = String(charts.length);
    status.dataset.drawn = String(drawn);
    status.dataset.errors = String(errors.length);
    const ok = errors.length === 0 && drawn === charts.length && charts.length > 0;
    status.dataset.state = ok ? "ok" : "failed";
    status.textContent = (ok ? "ok: " : "FAILED: ") + drawn + " of " + charts.length + " charts drawn" +
                         (errors.length ? "; errors: " + errors.join(" | ") : "");
  }
  // Builds the page with `build`, then checks it once the browser has drawn it.
  function run(build) {
    try {
      build();
    } catch (failure) {
      errors.push(String(failure && failure.stack ? failure.stack : failure));
    }
    window.requestAnimationFrame(() => setTimeout(finish, 0));
  }
  return {element: element, format: format, table: table, addChart: addChart, run: run};
})();
