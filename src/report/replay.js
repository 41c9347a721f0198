// The replay of report.html (aerie::report::html): the time slider and the play button move
// the UAVs on the site map, show the parts in the structure as they are assembled and move a
// cursor over the Gantt chart; hovering a step shows it. No library, no network.
(() => {
  'use strict';
  const NS = 'http://www.w3.org/2000/svg';
  const data = JSON.parse(document.getElementById('mission-data').textContent);
  const slider = document.getElementById('time');
  const clock = document.getElementById('clock');
  const play = document.getElementById('play');
  const speed = document.getElementById('speed');
  const tip = document.getElementById('tip');
  const fmt = (x) => (Math.round(x * 10) / 10).toString();
  const svgEl = (name, attrs) => {
    const e = document.createElementNS(NS, name);
    for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
    return e;
  };

  // UAV markers on the site map, placed with the map's world frame.
  const site = document.querySelector('#fig-site svg.site');
  const world = site.dataset.world.split(' ').map(Number);
  const toSvg = (x, y) => [world[0] + world[2] * x, world[1] - world[2] * y];
  const layer = svgEl('g', { class: 'uav-markers' });
  site.appendChild(layer);
  const markers = data.uavs.map((u) => {
    const g = svgEl('g', { class: 'uav-marker', 'data-uav': u.name });
    const dot = svgEl('circle', { r: 7, fill: u.colour, stroke: '#fff', 'stroke-width': 2 });
    const name = svgEl('text', { class: 'label', 'font-size': 10, 'font-weight': 'bold', fill: u.colour, stroke: '#fff', 'stroke-width': 2.5, 'paint-order': 'stroke' });
    name.textContent = u.name;
    const leader = svgEl('line', { stroke: u.colour, 'stroke-width': 1 });
    g.append(leader, dot, name);
    layer.appendChild(g);
    // The name's box, estimated as the site map estimates its own labels' (aerie::report::site).
    const w = 0.68 * 10 * [...u.name].length + 2;
    return { u, g, dot, name, leader, w };
  });
  // The map's labels and markers (their boxes, data-box="x0 y0 x1 y1"), which the UAVs'
  // names keep clear of; each name goes at the first place around its UAV, nearest first,
  // that covers none of them, no UAV and no name placed before it (else the least covered).
  const fixed = [...site.querySelectorAll('[data-box]')].map((e) => e.dataset.box.split(' ').map(Number));
  const overlap = (a, b) =>
    Math.max(0, Math.min(a[2], b[2]) - Math.max(a[0], b[0])) * Math.max(0, Math.min(a[3], b[3]) - Math.max(a[1], b[1]));
  const AROUND = [[1, -1], [1, 0], [1, 1], [-1, -1], [-1, 0], [-1, 1], [0, -1], [0, 1]];
  const nameBox = (x, y, w, taken) => {
    const h = 11.5;
    let best = null;
    for (const d of [0, 6, 12, 20, 30]) {
      for (const [ox, oy] of AROUND) {
        const bx = ox > 0 ? x + 9 + d : ox < 0 ? x - 9 - d - w : x - w / 2;
        const by = oy < 0 ? y - 9 - d - h : oy > 0 ? y + 9 + d : y - h / 2;
        const b = [bx, by, bx + w, by + h];
        const cost = taken.reduce((c, t) => c + overlap(b, t), 0);
        if (!best || cost < best.cost) best = { b, cost, far: d > 0 };
        if (cost === 0) return best;
      }
    }
    return best;
  };
  const place = (u, t) => {
    let p = u.home;
    for (const [s, e, x0, y0, x1, y1] of u.legs) {
      if (t < s) break;
      if (t < e && e > s) {
        const f = (t - s) / (e - s);
        return [x0 + (x1 - x0) * f, y0 + (y1 - y0) * f];
      }
      p = [x1, y1];
    }
    return p;
  };

  // Parts: their shapes and labels in the structure's view, their footprints on the map.
  const partEls = new Map(data.parts.map((p) => [p.name, []]));
  const collect = (selector) => {
    for (const e of document.querySelectorAll(selector)) {
      const list = partEls.get(e.dataset.part);
      if (list) list.push(e);
    }
  };
  collect('#fig-structure svg.structure g.view g.part');
  collect('#fig-structure svg.structure g.labels text.label');
  collect('#fig-site svg.site g.footprint polygon');
  const partState = (p, t) => {
    if (p.end === null || t < p.start) return 'waiting';
    return t >= p.end ? 'assembled' : 'placing';
  };

  // The Gantt chart: its time axis (first grid line = 0, the makespan line) and a cursor.
  const gantt = document.querySelector('#fig-gantt svg');
  let ganttX = null;
  let cursor = null;
  if (gantt) {
    const zero = gantt.querySelector('g.axis line');
    const end = gantt.querySelector('g.makespan line');
    const bands = [...gantt.querySelectorAll('g.rows rect')];
    if (zero && end && bands.length) {
      const x0 = Number(zero.getAttribute('x1'));
      const xm = Number(end.getAttribute('x1'));
      ganttX = (t) => (data.makespan > 0 ? x0 + ((xm - x0) * t) / data.makespan : x0);
      const top = Math.min(...bands.map((b) => Number(b.getAttribute('y'))));
      const bottom = Math.max(...bands.map((b) => Number(b.getAttribute('y')) + Number(b.getAttribute('height'))));
      cursor = svgEl('line', { id: 'gantt-cursor', y1: top - 6, y2: bottom + 6, stroke: '#111', 'stroke-width': 2 });
      gantt.appendChild(cursor);
    }
  }

  // The steps of each UAV, for the table of what each one does now.
  const rowsNow = new Map([...document.querySelectorAll('#now tr[data-uav]')].map((r) => [r.dataset.uav, r]));
  const stepsOf = new Map(data.uavs.map((u) => [u.name, []]));
  data.steps.forEach((s) => s.rows.forEach((r) => stepsOf.get(r)?.push(s)));
  const stepText = (s) => `${s.op.replace(/^!+/, '')} ${s.args.join(' ')}`;

  let now = 0;
  const show = (t) => {
    now = Math.max(0, Math.min(data.makespan, t));
    document.body.dataset.time = String(now);
    slider.value = String(now);
    clock.textContent = `t = ${fmt(now)} s of ${fmt(data.makespan)} s`;
    const at = markers.map((m) => toSvg(...place(m.u, now)));
    const taken = fixed.concat(at.map(([x, y]) => [x - 8, y - 8, x + 8, y + 8]));
    markers.forEach((m, k) => {
      const [x, y] = at[k];
      m.dot.setAttribute('cx', x);
      m.dot.setAttribute('cy', y);
      const { b, far } = nameBox(x, y, m.w, taken);
      taken.push(b);
      m.name.setAttribute('x', b[0] + 1);
      m.name.setAttribute('y', b[1] + 9);
      m.name.dataset.box = b.map((v) => v.toFixed(1)).join(' ');
      const to = [Math.min(Math.max(x, b[0]), b[2]), Math.min(Math.max(y, b[1]), b[3])];
      m.leader.setAttribute('x1', x);
      m.leader.setAttribute('y1', y);
      m.leader.setAttribute('x2', to[0]);
      m.leader.setAttribute('y2', to[1]);
      m.leader.setAttribute('visibility', far ? 'visible' : 'hidden');
    });
    for (const p of data.parts) {
      const st = partState(p, now);
      for (const e of partEls.get(p.name)) e.dataset.state = st;
    }
    if (cursor) {
      const x = ganttX(now);
      cursor.setAttribute('x1', x);
      cursor.setAttribute('x2', x);
    }
    for (const [uav, row] of rowsNow) {
      const s = (stepsOf.get(uav) || []).find((q) => q.start <= now && now < q.end);
      row.querySelector('.op').textContent = s ? stepText(s) : (now >= data.makespan ? 'done' : 'waiting');
      row.querySelector('.from').textContent = s ? `${fmt(s.start)} s` : '';
      row.querySelector('.until').textContent = s ? `${fmt(s.end)} s` : '';
    }
  };

  // Play: the mission's seconds run `speed` times faster than the wall clock.
  let running = false;
  let last = 0;
  const frame = (ms) => {
    if (!running) return;
    const dt = last ? (ms - last) / 1000 : 0;
    last = ms;
    show(now + dt * Number(speed.value));
    if (now >= data.makespan) {
      running = false;
      play.textContent = 'Play';
      return;
    }
    requestAnimationFrame(frame);
  };
  play.addEventListener('click', () => {
    running = !running;
    play.textContent = running ? 'Pause' : 'Play';
    if (running) {
      if (now >= data.makespan) show(0);
      last = 0;
      requestAnimationFrame(frame);
    }
  });
  slider.addEventListener('input', () => show(Number(slider.value)));
  slider.addEventListener('change', () => history.replaceState(null, '', `#t=${fmt(now)}`));

  // Hover: a step's operator, arguments, start and duration.
  const showTip = (ev, html) => {
    tip.innerHTML = html;
    tip.hidden = false;
    tip.style.left = `${ev.pageX + 14}px`;
    tip.style.top = `${ev.pageY + 12}px`;
  };
  const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
  document.addEventListener('mouseover', (ev) => {
    const el = ev.target.closest('[data-step]');
    if (el && (gantt?.contains(el) || site.contains(el))) {
      const s = data.steps[Number(el.dataset.step)];
      if (s) {
        showTip(ev, `<b>${esc(s.op)}</b> ${esc(s.args.join(' '))}<br>start ${fmt(s.start)} s, duration ${fmt(s.duration)} s, end ${fmt(s.end)} s<br>${esc(s.rows.join(', '))}`);
        return;
      }
    }
    const node = ev.target.closest('#dependencies g.node');
    document.querySelectorAll('#dependencies .hl').forEach((e) => e.classList.remove('hl'));
    if (node) {
      const part = node.dataset.part;
      node.classList.add('hl');
      document.querySelectorAll('#dependencies path.edge').forEach((e) => {
        if (e.dataset.from === part || e.dataset.to === part) e.classList.add('hl');
      });
    }
    tip.hidden = true;
  });

  const fromHash = () => {
    const m = /(?:^#|&)t=([0-9.eE+-]+)/.exec(location.hash);
    show(m ? Number(m[1]) : 0);
  };
  window.addEventListener('hashchange', fromHash);
  fromHash();
})();
