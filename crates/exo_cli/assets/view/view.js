// exofmu view: data, forward kinematics (float64, as exo_rigid), plots and the clock.
// The 3D drawing (render.js, three.js) only reads window.exofmuView; the FK here does not depend
// on it, so the browser test can check the poses even without WebGL.
"use strict";
(function () {
  const data = JSON.parse(document.getElementById("exofmu-data").textContent);

  // --- forward kinematics: the same composition as exo_rigid's RigidBodyModel::frames ---------
  // 3x3 matrices are row-major arrays of 9 numbers.
  function mul(a, b) {
    const c = new Array(9);
    for (let i = 0; i < 3; i++)
      for (let j = 0; j < 3; j++)
        c[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
    return c;
  }
  function apply(a, v) {
    return [
      a[0] * v[0] + a[1] * v[1] + a[2] * v[2],
      a[3] * v[0] + a[4] * v[1] + a[5] * v[2],
      a[6] * v[0] + a[7] * v[1] + a[8] * v[2],
    ];
  }
  // Per body: origin · Rot(axis, q) = along + cos q · across + sin q · turn (Rodrigues), as in Rust.
  const split = data.bodies.map((b) => {
    const a = b.axis, R = b.origin_R;
    const aat = [a[0] * a[0], a[0] * a[1], a[0] * a[2], a[1] * a[0], a[1] * a[1], a[1] * a[2], a[2] * a[0], a[2] * a[1], a[2] * a[2]];
    const cross = [0, -a[2], a[1], a[2], 0, -a[0], -a[1], a[0], 0];
    const along = mul(R, aat);
    return { along, across: R.map((x, k) => x - along[k]), turn: mul(R, cross) };
  });

  /// World pose {p, R} of every link in data.links at joint angles q (rad).
  function linkPoses(q) {
    const frames = [];
    data.bodies.forEach((b, i) => {
      const parent = b.parent === null ? { R: [1, 0, 0, 0, 1, 0, 0, 0, 1], p: [0, 0, 0] } : frames[b.parent];
      let R, p;
      if (b.kind === "revolute") {
        const s = Math.sin(q[i]), c = Math.cos(q[i]), m = split[i];
        R = m.along.map((x, k) => x + m.across[k] * c + m.turn[k] * s);
        p = b.origin_p;
      } else {
        R = b.origin_R;
        const d = apply(b.origin_R, b.axis);
        p = b.origin_p.map((x, k) => x + d[k] * q[i]);
      }
      const dp = apply(parent.R, p);
      frames.push({ R: mul(parent.R, R), p: parent.p.map((x, k) => x + dp[k]) });
    });
    return data.links.map((l) => {
      if (l.body === null) return { link: l.link, p: l.pose_p.slice(), R: l.pose_R.slice() };
      const f = frames[l.body], dp = apply(f.R, l.pose_p);
      return { link: l.link, p: f.p.map((x, k) => x + dp[k]), R: mul(f.R, l.pose_R) };
    });
  }

  // --- samples and time -------------------------------------------------------------------------
  const plants = data.plants;
  const main = plants[0];
  const tEnd = main.t_s[main.t_s.length - 1];
  /// Index of the last sample at or before t (zero-order hold: the page shows recorded states only).
  function sampleIndex(run, t) {
    const ts = run.t_s;
    let lo = 0, hi = ts.length - 1;
    if (t <= ts[0]) return 0;
    if (t >= ts[hi]) return hi;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (ts[mid] <= t) lo = mid; else hi = mid;
    }
    return lo;
  }
  // The end-effector paths: every kept sample, recorded and reference.
  const ee = data.end_effector_link;
  const paths = plants.map((run) => ({
    q: run.q_rad.map((q) => linkPoses(q)[ee].p),
    ref: run.q_ref_rad.map((q) => linkPoses(q)[ee].p),
  }));

  const view = {
    data,
    time: 0,
    linkPoses,
    sampleIndex,
    paths,
    /// Poses of plant `k` at time t: recorded q and reference x_d, with the sample used.
    posesAt(t, k = 0) {
      const run = plants[k], i = sampleIndex(run, t);
      return { i, t_s: run.t_s[i], q: linkPoses(run.q_rad[i]), ref: linkPoses(run.q_ref_rad[i]) };
    },
    listeners: [],
    setTime(t) {
      view.time = Math.min(Math.max(t, 0), tEnd);
      slider.value = view.time;
      clock.textContent = "t = " + view.time.toFixed(3) + " s";
      drawPlots();
      view.listeners.forEach((f) => f(view.time));
    },
  };
  window.exofmuView = view;

  // --- plots: e1 and tau per joint, with a cursor ----------------------------------------------
  const colours = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"];
  const spanSelect = document.getElementById("span");
  function drawPlot(canvas, key, label) {
    const dpr = window.devicePixelRatio || 1;
    const w = canvas.clientWidth, h = canvas.clientHeight;
    canvas.width = Math.max(1, w * dpr); canvas.height = Math.max(1, h * dpr);
    const g = canvas.getContext("2d");
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.clearRect(0, 0, w, h);
    const span = spanSelect.value === "all" ? tEnd : Math.min(tEnd, Number(spanSelect.value));
    const left = 58, right = 10, top = 18, bottom = 22;
    const end = sampleIndex(main, span);
    let lo = Infinity, hi = -Infinity;
    for (let i = 0; i <= end; i++) for (const v of main[key][i]) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    if (!(hi > lo)) { hi = lo + 1; }
    const pad = 0.05 * (hi - lo); lo -= pad; hi += pad;
    const X = (t) => left + (w - left - right) * t / span;
    const Y = (v) => top + (h - top - bottom) * (hi - v) / (hi - lo);
    g.strokeStyle = "#bbb"; g.lineWidth = 1;
    g.strokeRect(left, top, w - left - right, h - top - bottom);
    if (lo < 0 && hi > 0) { g.beginPath(); g.moveTo(left, Y(0)); g.lineTo(w - right, Y(0)); g.stroke(); }
    g.fillStyle = "#333"; g.font = "11px sans-serif";
    g.fillText(label, left, 12);
    g.fillText(hi.toPrecision(3), 2, top + 8); g.fillText(lo.toPrecision(3), 2, h - bottom);
    g.fillText("0", left - 3, h - 6); g.fillText(span.toPrecision(3) + " s", w - right - 40, h - 6);
    for (let j = 0; j < colours.length; j++) {
      g.strokeStyle = colours[j]; g.beginPath();
      for (let i = 0; i <= end; i++) {
        const x = X(main.t_s[i]), y = Y(main[key][i][j]);
        if (i === 0) g.moveTo(x, y); else g.lineTo(x, y);
      }
      g.stroke();
      g.fillStyle = colours[j]; g.fillText("joint " + (j + 1), left + 120 + 52 * j, 12);
    }
    if (view.time <= span) {
      g.strokeStyle = "#000"; g.lineWidth = 1.5; g.beginPath();
      g.moveTo(X(view.time), top); g.lineTo(X(view.time), h - bottom); g.stroke();
    }
  }
  function drawPlots() {
    drawPlot(document.getElementById("plot-e1"), "e1_rad", "e1 = q − x_d (rad)");
    drawPlot(document.getElementById("plot-tau"), "tau_nm", "τ (N·m)");
  }

  // --- controls ---------------------------------------------------------------------------------
  const slider = document.getElementById("time");
  const clock = document.getElementById("clock");
  const play = document.getElementById("play");
  const speed = document.getElementById("speed");
  const slow = document.getElementById("slow");
  slider.max = tEnd;
  slider.addEventListener("input", () => view.setTime(Number(slider.value)));
  spanSelect.addEventListener("change", drawPlots);
  window.addEventListener("resize", drawPlots);
  let playing = false, last = null;
  /// Moves the clock on by `wallMs` of wall time at the chosen speed, 20 times slower while
  /// t < 0.1 s if slow motion is on; at most 0.1 s of wall time per call (a hidden tab or a
  /// stalled frame does not skip ahead); back to 0 at the end.
  view.advance = function (wallMs) {
    let rate = Number(speed.value);
    if (slow.checked && view.time < 0.1) rate *= 0.05;
    const t = view.time + rate * Math.min(wallMs, 100) / 1000;
    view.setTime(t >= tEnd ? 0 : t);
  };
  function tick(now) {
    if (!playing) return;
    if (last !== null) view.advance(now - last);
    last = now;
    requestAnimationFrame(tick);
  }
  play.addEventListener("click", () => {
    playing = !playing; last = null; play.textContent = playing ? "pause" : "play";
    if (playing) requestAnimationFrame(tick);
  });
  document.getElementById("notes").textContent = data.notes.join(" · ");
  document.getElementById("legend").innerHTML = plants
    .map((p, k) => `<span style="color:${p.colour}">■</span> ${p.name}` + (k === 0 ? " · ghost: reference x_d(t)" : ""))
    .join("<br>");

  // --- URL hash: #t=1&span=1 sets the time and the plot span; #fk=0,0.5,1 writes the poses at
  // those times into <pre id="fk-dump"> (for `chromium --dump-dom`, the browser test). ----------
  // #frame=WxH fixes the page's size in CSS pixels (the same layout in every browser window).
  const hash = new URLSearchParams(location.hash.slice(1));
  if (hash.has("frame")) {
    const [fw, fh] = hash.get("frame").split("x").map(Number);
    const app = document.getElementById("app");
    app.style.width = fw + "px"; app.style.height = fh + "px";
  }
  if (hash.has("span")) spanSelect.value = hash.get("span");
  if (hash.has("fk")) {
    const out = hash.get("fk").split(",").map(Number).map((t) => {
      const s = view.posesAt(t);
      return { t_requested: t, t_s: s.t_s, q: s.q, ref: s.ref, path_q: paths[0].q[s.i], path_ref: paths[0].ref[s.i] };
    });
    document.getElementById("fk-dump").textContent = JSON.stringify(out);
  }
  view.setTime(hash.has("t") ? Number(hash.get("t")) : 0);
  // #advance=N,MS steps the clock N times by MS of wall time (#slow=0: without slow motion), as
  // playing does frame by frame: the browser test checks the speeds.
  if (hash.get("slow") === "0") slow.checked = false;
  if (hash.has("advance")) {
    const [n, ms] = hash.get("advance").split(",").map(Number);
    for (let i = 0; i < n; i++) view.advance(ms);
    clock.dataset.time = String(view.time);
  }
})();
