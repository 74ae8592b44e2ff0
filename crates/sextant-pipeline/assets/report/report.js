// Builds every panel of a Sextant report from the JSON document embedded in the page
// (script#report-data) with uPlot. Each panel's section records what it drew in data
// attributes (data-drawn, data-points: the non-null points inside the current view, a table's
// rows, 1 for a one-line note), which
// the browser tests read. A chart is built when its panel comes near the viewport, so the
// first screen draws without waiting for the rest of a long report. window.sextantCharts
// holds the charts built so far, window.sextantReadyMs the time from navigation start to the
// first drawing of every chart of the first screen.
(function () {
  'use strict';
  const doc = JSON.parse(document.getElementById('report-data').textContent);
  const main = document.getElementById('panels');
  const charts = [];
  window.sextantCharts = charts;
  // Charts of the first screen (the observer's first report), and how many have drawn.
  let expected = null;
  let drawnOnce = 0;
  function ready() {
    if (window.sextantReadyMs === undefined) window.sextantReadyMs = performance.now();
  }

  function width() {
    return Math.max(320, Math.min(1200, main.clientWidth - 24));
  }

  // A linear scatter chart is square (equal metres on both axes), any other chart wide.
  function size(square) {
    const w = width();
    return square ? { width: Math.min(640, w), height: Math.min(640, w) } : { width: w, height: 300 };
  }

  // Non-null points of a chart's series inside the current x (and, for scatter, y) view.
  function pointsInView(u, scatter) {
    const xs = u.scales.x;
    let n = 0;
    for (let i = 1; i < u.series.length; i++) {
      const d = scatter ? u.data[i] : [u.data[0], u.data[i]];
      const ys = u.scales[scatter ? 'y' : u.series[i].scale];
      if (!d || !d[0]) continue;
      for (let j = 0; j < d[0].length; j++) {
        const x = d[0][j], y = d[1][j];
        if (x == null || y == null) continue;
        if (x < xs.min || x > xs.max) continue;
        if (scatter && (y < ys.min || y > ys.max)) continue;
        n++;
      }
    }
    return n;
  }

  // Tick labels with three significant digits, in exponent form for very small or large
  // values (uPlot's default would print 1e-5 as 0).
  function ticks(u, splits) {
    return splits.map((v) => {
      if (v == null) return '';
      const a = Math.abs(v);
      if (a !== 0 && (a < 1e-3 || a >= 1e6)) return v.toExponential(1);
      return String(+v.toPrecision(3));
    });
  }

  function fade(color) {
    return color + '33';
  }

  function seriesOpts(s) {
    const o = { label: s.label, stroke: s.color, width: s.thin ? 0.5 : 1.5, spanGaps: false };
    if (s.points) {
      // Dots only: the point path builder draws the series itself.
      o.paths = uPlot.paths.points();
      o.points = { show: false, size: 5, fill: s.color, stroke: s.color };
    } else {
      o.points = { show: false };
    }
    if (s.thin) o.value = () => '';
    return o;
  }

  function chart(section, c) {
    const scatter = c.x.length === 0;
    const square = scatter && !c.log_x && !c.log_y;
    const box = document.createElement('div');
    section.appendChild(box);
    let data;
    if (scatter) {
      data = [null].concat(c.series.map((s) => [s.x, s.y]));
    } else {
      data = [c.x].concat(c.series.map((s) => s.y));
    }
    const opts = {
      ...size(square),
      mode: scatter ? 2 : 1,
      scales: {
        x: { time: false, distr: c.log_x ? 3 : 1 },
        y: { distr: c.log_y ? 3 : 1 },
      },
      axes: [{ label: c.x_label, values: ticks }, { label: c.y_label, size: 70, values: ticks }],
      series: [scatter ? {} : { label: c.x_label }].concat(c.series.map(seriesOpts)),
      bands: c.bands.map((b) => ({
        series: [b[0] + 1, b[1] + 1],
        fill: fade(c.series[b[0]].color),
      })),
      cursor: { drag: { x: true, y: scatter, uni: 20 } },
      legend: { live: true },
      hooks: {
        draw: [(u) => {
          if (section.dataset.drawn !== '1' && section.dataset.first === '1' && ++drawnOnce === expected) ready();
          section.dataset.drawn = '1';
          section.dataset.points = String(pointsInView(u, scatter));
        }],
      },
    };
    if (square) {
      // Equal metres on both axes: the larger span sets both ranges (log-log charts keep
      // uPlot's own ranges).
      const all = (k) => c.series.flatMap((s) => s[k]).filter((v) => v != null && isFinite(v));
      const xs = all('x'), ys = all('y');
      if (xs.length && ys.length) {
        const lo = (a) => a.reduce((m, v) => Math.min(m, v), Infinity);
        const hi = (a) => a.reduce((m, v) => Math.max(m, v), -Infinity);
        const cx = (lo(xs) + hi(xs)) / 2, cy = (lo(ys) + hi(ys)) / 2;
        const half = Math.max(hi(xs) - lo(xs), hi(ys) - lo(ys), 1e-6) * 0.55;
        opts.scales.x.range = (u, mn, mx) => (mn == null ? [cx - half, cx + half] : [mn, mx]);
        opts.scales.y.range = (u, mn, mx) => (mn == null ? [cy - half, cy + half] : [mn, mx]);
        opts.scales.x.auto = false;
        opts.scales.y.auto = false;
        opts.scales.x.min = cx - half; opts.scales.x.max = cx + half;
        opts.scales.y.min = cy - half; opts.scales.y.max = cy + half;
      }
    }
    const u = new uPlot(opts, data, box);
    u.sextantScatter = scatter;
    u.sextantSquare = square;
    charts.push(u);
    if (c.note) {
      const p = document.createElement('p');
      p.className = 'note';
      p.textContent = c.note;
      section.appendChild(p);
    }
  }

  function table(section, t) {
    const el = document.createElement('table');
    const head = el.createTHead().insertRow();
    for (const h of t.columns) {
      const th = document.createElement('th');
      th.textContent = h;
      head.appendChild(th);
    }
    const body = el.createTBody();
    for (const r of t.rows) {
      const tr = body.insertRow();
      for (const v of r) tr.insertCell().textContent = v;
    }
    section.appendChild(el);
    section.dataset.drawn = '1';
    section.dataset.points = String(t.rows.length);
  }

  // A one-line panel: what the report leaves out and why.
  function note(section, n) {
    const p = document.createElement('p');
    p.className = 'note';
    p.textContent = n.text;
    section.appendChild(p);
    section.dataset.drawn = '1';
    section.dataset.points = '1';
  }

  const waiting = new Map();
  const observer = new IntersectionObserver((entries) => {
    const near = entries.filter((e) => e.isIntersecting && waiting.has(e.target));
    if (expected === null) {
      expected = near.length;
      for (const e of near) e.target.dataset.first = '1';
      if (expected === 0) ready();
    }
    for (const e of near) {
      const p = waiting.get(e.target);
      waiting.delete(e.target);
      observer.unobserve(e.target);
      e.target.style.minHeight = '';
      chart(e.target, p);
    }
  }, { rootMargin: '200px 0px' });

  doc.panels.forEach((p, i) => {
    const section = document.createElement('section');
    section.className = 'panel';
    section.id = 'panel-' + i;
    section.dataset.kind = p.kind;
    const h = document.createElement('h2');
    h.textContent = p.title;
    section.appendChild(h);
    main.appendChild(section);
    if (p.kind === 'chart') {
      // Room for the chart until it is built, so the page does not jump.
      section.style.minHeight = (size(p.x.length === 0 && !p.log_x && !p.log_y).height + 90) + 'px';
      waiting.set(section, p);
      observer.observe(section);
    } else if (p.kind === 'note') {
      note(section, p);
    } else {
      table(section, p);
    }
  });

  window.addEventListener('resize', () => {
    for (const u of charts) u.setSize(size(u.sextantSquare));
  });
})();
