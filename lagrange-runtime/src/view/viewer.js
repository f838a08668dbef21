// The lagrange animation viewer: draws the scene in SCENE (embedded by lagrange_runtime::view) on a 2D canvas with
// the same camera, draw list and painter's algorithm as the runtime's PNG renderer (camera.rs, draw.rs).
// Written for lagrange, under the workspace's licence (MIT OR Apache-2.0); it uses no other code.
"use strict";
(function () {
  const S = SCENE;
  const FOV = 40 * Math.PI / 180, AZ = -60 * Math.PI / 180, EL = 25 * Math.PI / 180, FILL = 0.9, NEAR = 1e-3;
  const SIDES = 16, GRID = "rgb(225,225,225)", OUTLINE = 0.6;
  const canvas = document.getElementById("view"), ctx = canvas.getContext("2d");
  const slider = document.getElementById("time"), label = document.getElementById("clock");
  const play = document.getElementById("play"), speedBox = document.getElementById("speed");
  const n = S.times.length, t0 = S.times[0], t1 = S.times[n - 1];
  const lo = S.bounds[0], hi = S.bounds[1];
  let W = 0, H = 0, cam = null, t = t0, playing = true, speed = 1, last = null;

  // Vector helpers.
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const norm = (a) => { const l = Math.sqrt(dot(a, a)); return l > 0 ? [a[0] / l, a[1] / l, a[2] / l] : a; };

  // The fitted camera of camera.rs, Camera::fit.
  function fit() {
    const c = [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2];
    if (S.dim === 2) {
      const w = Math.max(hi[0] - lo[0], 1e-9), h = Math.max(hi[1] - lo[1], 1e-9);
      return { centre: [c[0], c[1]], scale: FILL * Math.min(W / w, H / h) };
    }
    const d = sub(hi, lo), radius = Math.max(0.5 * Math.sqrt(dot(d, d)), 1e-9);
    const half = Math.atan(FILL * Math.tan(FOV / 2) * Math.min(W / H, 1));
    return { target: c, azimuth: AZ, elevation: EL, distance: radius / Math.sin(half) };
  }

  function basis() {
    const ce = Math.cos(cam.elevation), se = Math.sin(cam.elevation), c = cam.target;
    const eye = [c[0] + cam.distance * ce * Math.cos(cam.azimuth), c[1] + cam.distance * ce * Math.sin(cam.azimuth),
      c[2] + cam.distance * se];
    const f = norm(sub(c, eye)), r = norm(cross(f, [0, 0, 1])), u = cross(r, f);
    return { eye, r, u, f };
  }

  const focal = () => (H / 2) / Math.tan(FOV / 2);
  let B = null;
  function project(p) {
    if (S.dim === 2) return [W / 2 + cam.scale * (p[0] - cam.centre[0]), H / 2 - cam.scale * (p[1] - cam.centre[1]), 0];
    const v = sub(p, B.eye), depth = dot(v, B.f);
    if (depth < NEAR) return null;
    const F = focal();
    return [W / 2 + F * dot(v, B.r) / depth, H / 2 - F * dot(v, B.u) / depth, depth];
  }

  const rgb = (c, s) => "rgb(" + c.map((v) => Math.min(255, Math.max(0, Math.round(v * s)))).join(",") + ")";
  const hex = (h) => [1, 3, 5].map((i) => parseInt(h.substr(i, 2), 16));
  // Shading rounds to whole channels first, as draw.rs's `shaded` does, before an outline darkens it again.
  const shadeC = (c, s) => c.map((v) => Math.min(255, Math.max(0, Math.round(v * s))));
  function apply(P, p) {
    return [P[0] * p[0] + P[1] * p[1] + P[2] * p[2] + P[9], P[3] * p[0] + P[4] * p[1] + P[5] * p[2] + P[10],
      P[6] * p[0] + P[7] * p[1] + P[8] * p[2] + P[11]];
  }
  const rot = (P, v) => [P[0] * v[0] + P[1] * v[1] + P[2] * v[2], P[3] * v[0] + P[4] * v[1] + P[5] * v[2],
    P[6] * v[0] + P[7] * v[1] + P[8] * v[2]];

  // The frame shown at time t: the last at or before it.
  function frameAt(time) {
    let a = 0, b = n;
    while (a < b) { const m = (a + b) >> 1; if (S.times[m] <= time) a = m + 1; else b = m; }
    return Math.max(a - 1, 0);
  }

  function gridStep(extent) {
    const raw = Math.max(extent / 5, 1e-9), p = Math.pow(10, Math.floor(Math.log10(raw))), m = raw / p;
    return p * (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10);
  }

  // The draw list of draw.rs: the grid first, then the primitives far to near.
  function drawList(frame) {
    const list = [], grid = [];
    const seg = (a, b, width, colour, into) => {
      const p = project(a), q = project(b);
      if (p && q) into.push({ depth: (p[2] + q[2]) / 2, kind: "stroke", points: [p, q], width, colour });
    };
    if (S.dim === 2) {
      const hw = W / 2 / cam.scale, hh = H / 2 / cam.scale, step = gridStep(2 * Math.max(hw, hh));
      const x0 = cam.centre[0] - hw, x1 = cam.centre[0] + hw, y0 = cam.centre[1] - hh, y1 = cam.centre[1] + hh;
      for (let x = Math.ceil(x0 / step) * step; x <= x1; x += step) seg([x, y0, 0], [x, y1, 0], 1, GRID, grid);
      for (let y = Math.ceil(y0 / step) * step; y <= y1; y += step) seg([x0, y, 0], [x1, y, 0], 1, GRID, grid);
    } else {
      const z = Math.min(lo[2], 0), cx = (lo[0] + hi[0]) / 2, cy = (lo[1] + hi[1]) / 2;
      const half = 0.5 * Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-9), step = gridStep(2 * half);
      const k = Math.ceil(half / step), gx = Math.round(cx / step) * step, gy = Math.round(cy / step) * step;
      const reach = k * step;
      for (let i = -k; i <= k; i++) {
        const o = i * step;
        seg([gx + o, gy - reach, z], [gx + o, gy + reach, z], 1, GRID, grid);
        seg([gx - reach, gy + o, z], [gx + reach, gy + o, z], 1, GRID, grid);
      }
    }
    let order = 0;
    const push = (p) => { order -= 1; if (S.dim === 2) p.depth = order; list.push(p); };
    const light = S.dim === 3 ? norm([0, 1, 2].map((i) => -B.f[i] + 0.6 * B.u[i] - 0.3 * B.r[i])) : [0, 0, 1];
    const shade = (nv) => 0.4 + 0.6 * Math.abs(dot(norm(nv), light));
    const solids = (moving) => { for (const sh of S.shapes.filter((x) => (x.poses.length !== 12) === moving)) {
      const P = sh.poses.length === 12 ? sh.poses : sh.poses.slice(12 * frame, 12 * frame + 12);
      const colour = hex(sh.colour), g = sh.geometry;
      const face = (corners, normal, closed) => {
        if (S.dim === 3 && closed) {
          const c = corners.reduce((s, p) => [s[0] + p[0], s[1] + p[1], s[2] + p[2]], [0, 0, 0]).map((v) => v / corners.length);
          if (dot(normal, sub(c, B.eye)) >= 0) return;
        }
        const pts = corners.map(project);
        if (pts.some((p) => !p)) return;
        const depth = pts.reduce((s, p) => s + p[2], 0) / pts.length;
        const fill = S.dim === 3 ? shadeC(colour, shade(normal)) : colour;
        push({ depth, kind: "polygon", points: pts, fill: rgb(fill, 1), outline: rgb(fill, OUTLINE) });
      };
      if (g.kind === "cuboid" && S.dim === 3) {
        const h = g.size.map((s) => s / 2);
        for (let k = 0; k < 3; k++) for (const s of [-1, 1]) {
          const i = (k + 1) % 3, j = (k + 2) % 3;
          const corner = (a, b) => { const p = [0, 0, 0]; p[k] = s * h[k]; p[i] = a * h[i]; p[j] = b * h[j]; return apply(P, p); };
          const nv = [0, 0, 0]; nv[k] = s;
          face([corner(-1, -1), corner(1, -1), corner(1, 1), corner(-1, 1)], rot(P, nv), true);
        }
      } else if (g.kind === "cylinder" && S.dim === 3) {
        const ring = (z) => Array.from({ length: SIDES }, (_, k) => {
          const a = 2 * Math.PI * k / SIDES; return apply(P, [g.radius * Math.cos(a), g.radius * Math.sin(a), z]);
        });
        const bottom = ring(-g.length / 2), top = ring(g.length / 2);
        for (let k = 0; k < SIDES; k++) {
          const l = (k + 1) % SIDES, a = 2 * Math.PI * (k + 0.5) / SIDES;
          face([bottom[k], bottom[l], top[l], top[k]], rot(P, [Math.cos(a), Math.sin(a), 0]), true);
        }
        face(bottom.slice().reverse(), rot(P, [0, 0, -1]), true);
        face(top, rot(P, [0, 0, 1]), true);
      } else if (g.kind === "sphere" || g.kind === "cylinder") {
        const c = project([P[9], P[10], P[11]]);
        if (!c) continue;
        const r = S.dim === 2 ? g.radius * cam.scale : focal() * g.radius / c[2];
        const fill = S.dim === 3 ? shadeC(colour, 0.85) : colour;
        push({ depth: c[2], kind: "disc", centre: c, radius: r, fill: rgb(fill, 1), outline: rgb(fill, OUTLINE) });
      } else if (g.kind === "cuboid") {
        const w = g.size[0] / 2, h = g.size[1] / 2;
        face([[-w, -h], [w, -h], [w, h], [-w, h]].map((p) => apply(P, [p[0], p[1], 0])), rot(P, [0, 0, 1]), false);
      } else if (g.kind === "polygon") {
        const cs = g.points.map((p) => apply(P, [p[0], p[1], 0]));
        let nv = cross(sub(cs[1], cs[0]), sub(cs[2], cs[0]));
        if (!(dot(nv, nv) > 0)) nv = rot(P, [0, 0, 1]);
        face(cs, nv, false);
      } else if (g.kind === "polyline") {
        const vs = g.points.map((p) => apply(P, p));
        if (g.closed) vs.push(vs[0]);
        const c = sh.colour;
        for (let k = 0; k + 1 < vs.length; k++) seg(vs[k], vs[k + 1], g.width, c, { push });
      }
    } };
    // Fixed shapes, traces, lines, then moving shapes, as in draw.rs.
    solids(false);
    for (const tr of S.traces) {
      for (let k = 0; k < frame; k++) {
        const a = tr.points.slice(3 * k, 3 * k + 3), b = tr.points.slice(3 * k + 3, 3 * k + 6);
        seg(a, b, tr.width, tr.colour, { push });
      }
    }
    for (const ln of S.lines) {
      const m = ln.vertices, base = 3 * m * frame, vs = [];
      for (let k = 0; k < m; k++) vs.push(ln.frames.slice(base + 3 * k, base + 3 * k + 3));
      for (let k = 0; k + 1 < m; k++) seg(vs[k], vs[k + 1], ln.width, ln.colour, { push });
      if (ln.markers > 0) for (const v of vs) {
        const p = project(v);
        if (p) push({ depth: p[2] - 1e-6, kind: "disc", centre: p, radius: ln.markers, fill: "#ffffff", outline: ln.colour });
      }
    }
    solids(true);
    // Stable, as in draw.rs: equal depths keep the scene's order.
    list.sort((a, b) => b.depth - a.depth);
    return grid.concat(list);
  }

  function paint(p) {
    ctx.lineCap = "round"; ctx.lineJoin = "round";
    if (p.kind === "stroke") {
      ctx.strokeStyle = p.colour; ctx.lineWidth = p.width;
      ctx.beginPath(); ctx.moveTo(p.points[0][0], p.points[0][1]); ctx.lineTo(p.points[1][0], p.points[1][1]); ctx.stroke();
    } else if (p.kind === "polygon") {
      ctx.beginPath(); ctx.moveTo(p.points[0][0], p.points[0][1]);
      for (const q of p.points.slice(1)) ctx.lineTo(q[0], q[1]);
      ctx.closePath(); ctx.fillStyle = p.fill; ctx.fill("evenodd");
      ctx.strokeStyle = p.outline; ctx.lineWidth = 1; ctx.stroke();
    } else {
      ctx.beginPath(); ctx.arc(p.centre[0], p.centre[1], Math.max(p.radius, 0), 0, 2 * Math.PI);
      ctx.fillStyle = p.outline; ctx.fill();
      ctx.beginPath(); ctx.arc(p.centre[0], p.centre[1], Math.max(p.radius - 1, 0), 0, 2 * Math.PI);
      ctx.fillStyle = p.fill; ctx.fill();
    }
  }

  function render() {
    const frame = frameAt(t);
    if (S.dim === 3) B = basis();
    ctx.setTransform(window.devicePixelRatio || 1, 0, 0, window.devicePixelRatio || 1, 0, 0);
    ctx.fillStyle = "#ffffff"; ctx.fillRect(0, 0, W, H);
    for (const p of drawList(frame)) paint(p);
    slider.value = String(t);
    label.textContent = "t = " + t.toFixed(3) + " s";
    document.body.dataset.frame = String(frame);
  }

  // Until the mouse moves the camera, a new window size fits it again (headless browsers lay the page out at
  // one size and resize it before the screenshot).
  let moved = false;
  function resize() {
    const dpr = window.devicePixelRatio || 1, box = canvas.getBoundingClientRect();
    W = Math.max(box.width, 1); H = Math.max(box.height, 1);
    canvas.width = Math.round(W * dpr); canvas.height = Math.round(H * dpr);
    if (!moved) { cam = fit(); applyView(); }
    render();
  }

  function setPlaying(p) { playing = p; play.textContent = p ? "❚❚" : "▶"; last = null; if (p) requestAnimationFrame(tick); }
  function tick(now) {
    if (!playing) return;
    if (last !== null) {
      t += (now - last) / 1000 * speed;
      if (t > t1) t = t0 + (t1 > t0 ? (t - t0) % (t1 - t0) : 0);
    }
    last = now; render(); requestAnimationFrame(tick);
  }

  // Options from the fragment or the query: t (seconds), paused, speed, az and el (degrees), zoom.
  const params = new URLSearchParams((location.hash || "").replace(/^#/, "") + "&" + location.search.replace(/^\?/, ""));
  slider.min = String(t0); slider.max = String(t1); slider.step = String(t1 > t0 ? (t1 - t0) / 1000 : 1);
  // The jumps, as ticks above the slider.
  const ticks = document.getElementById("jumps");
  for (const j of S.jumps) {
    const mark = document.createElement("div");
    mark.className = "jump"; mark.style.left = (t1 > t0 ? 100 * (j - t0) / (t1 - t0) : 0) + "%";
    mark.title = "jump at t = " + j.toFixed(4) + " s";
    ticks.appendChild(mark);
  }
  document.getElementById("title").textContent = S.title;
  document.title = S.title + " — lagrange viewer";
  // The camera options of the address, applied to a fitted camera.
  function applyView() {
    if (S.dim === 3) {
      if (params.has("az")) cam.azimuth = parseFloat(params.get("az")) * Math.PI / 180;
      if (params.has("el")) cam.elevation = parseFloat(params.get("el")) * Math.PI / 180;
      if (params.has("zoom")) cam.distance /= parseFloat(params.get("zoom")) || 1;
    } else if (params.has("zoom")) cam.scale *= parseFloat(params.get("zoom")) || 1;
  }
  if (params.has("t")) t = Math.min(Math.max(parseFloat(params.get("t")) || t0, t0), t1);
  if (params.has("speed")) speed = parseFloat(params.get("speed")) || 1;
  speedBox.value = String(speed);
  resize();
  setPlaying(!params.has("paused"));

  play.addEventListener("click", () => setPlaying(!playing));
  speedBox.addEventListener("change", () => { speed = parseFloat(speedBox.value) || 1; });
  slider.addEventListener("input", () => { t = parseFloat(slider.value); setPlaying(false); render(); });
  window.addEventListener("resize", resize);
  window.addEventListener("keydown", (e) => {
    if (e.key === " ") { setPlaying(!playing); e.preventDefault(); }
    const f = frameAt(t);
    if (e.key === "ArrowRight") { t = S.times[Math.min(f + 1, n - 1)]; setPlaying(false); render(); }
    if (e.key === "ArrowLeft") { t = S.times[Math.max(f - 1, 0)]; setPlaying(false); render(); }
  });
  // The mouse: in space, drag to orbit, shift- or right-drag to pan, wheel to zoom; in the plane, drag to pan and
  // wheel to zoom about the pointer; a double click fits the camera again.
  let drag = null;
  canvas.addEventListener("contextmenu", (e) => e.preventDefault());
  canvas.addEventListener("pointerdown", (e) => { drag = { x: e.clientX, y: e.clientY, pan: e.shiftKey || e.button === 2 }; canvas.setPointerCapture(e.pointerId); });
  canvas.addEventListener("pointerup", () => { drag = null; });
  canvas.addEventListener("pointermove", (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag.x = e.clientX; drag.y = e.clientY; moved = true;
    if (S.dim === 2) { cam.centre[0] -= dx / cam.scale; cam.centre[1] += dy / cam.scale; }
    else if (drag.pan) {
      const b = basis(), k = cam.distance / focal();
      for (let i = 0; i < 3; i++) cam.target[i] += k * (-dx * b.r[i] + dy * b.u[i]);
    } else {
      cam.azimuth -= dx * 0.01;
      cam.elevation = Math.min(Math.max(cam.elevation + dy * 0.01, -1.5), 1.5);
    }
    render();
  });
  canvas.addEventListener("wheel", (e) => {
    e.preventDefault(); moved = true;
    const k = Math.exp(e.deltaY * 0.001);
    if (S.dim === 3) cam.distance *= k;
    else {
      const box = canvas.getBoundingClientRect(), px = e.clientX - box.left, py = e.clientY - box.top;
      const wx = cam.centre[0] + (px - W / 2) / cam.scale, wy = cam.centre[1] - (py - H / 2) / cam.scale;
      cam.scale /= k;
      cam.centre[0] = wx - (px - W / 2) / cam.scale; cam.centre[1] = wy + (py - H / 2) / cam.scale;
    }
    render();
  }, { passive: false });
  canvas.addEventListener("dblclick", () => { moved = false; cam = fit(); applyView(); render(); });
})();
