"use strict";
// trlb plan player. Data: the JSON in #trlb-data (see render/html.rs). Workspace units are
// drawn directly: one group flips y (the workspace has y up), shapes sit in their own frame
// under translate(x y) rotate(theta), labels are drawn unflipped above everything.
(function () {
  const D = JSON.parse(document.getElementById("trlb-data").textContent);
  const NS = "http://www.w3.org/2000/svg";
  const W = D.workspace.width, H = D.workspace.height, M = Math.max(W, H);
  const TOL = D.workspace.tolerance, ANGLE_TOL = 1e-9;
  const SW = 0.004 * M;
  const n = D.actions.length;
  // The schedule over several arms (null without one): colours, homes and speeds by arm, per
  // action [arm, start, end, handoff, retreat].
  const A = D.arms;
  const $ = (id) => document.getElementById(id);
  const board = $("board"), slider = $("slider"), playBtn = $("play");

  function el(tag, attrs, parent) {
    const e = document.createElementNS(NS, tag);
    for (const k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }
  function shapeEl(o, parent, attrs) {
    const s = o.shape;
    let e;
    if (s.kind === "disc") e = el("circle", { r: s.radius }, parent);
    else if (s.kind === "ellipse") e = el("ellipse", { rx: s.length / 2, ry: s.width / 2 }, parent);
    else if (s.kind === "rectangle")
      e = el("rect", { x: -s.length / 2, y: -s.width / 2, width: s.length, height: s.width }, parent);
    else e = el("polygon", { points: s.points.map((p) => p[0] + "," + p[1]).join(" ") }, parent);
    for (const k in attrs) e.setAttribute(k, attrs[k]);
    return e;
  }
  // Pose [x, y, theta] as an SVG transform inside the flipped group (rotate is then
  // counter-clockwise on screen); k scales the shape about its label anchor a.
  function poseTransform(p, k, a) {
    let t = "translate(" + p[0] + " " + p[1] + ") rotate(" + (p[2] * 180) / Math.PI + ")";
    if (k !== 1) t += " translate(" + a[0] + " " + a[1] + ") scale(" + k + ") translate(" + -a[0] + " " + -a[1] + ")";
    return t;
  }
  function worldPoint(p, a) {
    const c = Math.cos(p[2]), s = Math.sin(p[2]);
    return [p[0] + c * a[0] - s * a[1], p[1] + s * a[0] + c * a[1]];
  }
  function angleDistance(a, b) {
    const d = (((a - b) % (2 * Math.PI)) + 2 * Math.PI) % (2 * Math.PI);
    return Math.min(d, 2 * Math.PI - d);
  }
  // As Instance::same_pose: a disc's angle is irrelevant.
  function samePose(p, q, disc) {
    return Math.abs(p[0] - q[0]) <= TOL && Math.abs(p[1] - q[1]) <= TOL && (disc || angleDistance(p[2], q[2]) <= ANGLE_TOL);
  }

  // The board.
  const pad = 0.02 * M;
  board.setAttribute("viewBox", -pad + " " + -pad + " " + (W + 2 * pad) + " " + (H + 2 * pad));
  const world = el("g", { transform: "translate(0 " + H + ") scale(1 -1)" }, board);
  el("rect", { x: 0, y: 0, width: W, height: H, fill: "#fbfbf8", stroke: "#444", "stroke-width": SW }, world);
  const goalLayer = el("g", { "pointer-events": "none" }, world), bodyLayer = el("g", {}, world), airLayer = el("g", {}, world);
  const labelLayer = el("g", {
    "text-anchor": "middle", "font-family": "DejaVu Sans, Arial, sans-serif", "font-weight": "bold",
    stroke: "#fff", "stroke-opacity": 0.85, "stroke-width": D.labelSize / 4, "paint-order": "stroke", "pointer-events": "none",
  }, board);
  const FONT = D.labelSize;
  const objs = D.objects.map((o, i) => {
    const goal = el("g", { transform: poseTransform(o.goal, 1, o.anchor), class: "goal", "data-id": o.id }, goalLayer);
    shapeEl(o, goal, {
      fill: "none", stroke: o.fill, "stroke-width": SW, "stroke-dasharray": 2.5 * SW + " " + 1.8 * SW,
    });
    const body = el("g", { class: "body", "data-id": o.id }, bodyLayer);
    const shadow = shapeEl(o, body, { fill: "#000", "fill-opacity": 0, transform: "translate(0 0)" });
    const shape = shapeEl(o, body, { fill: o.fill, stroke: o.stroke, "stroke-width": SW });
    const gp = worldPoint(o.goal, o.anchor);
    const goalLabel = el("text", {
      x: gp[0], y: H - gp[1], "font-size": 0.8 * FONT, fill: o.stroke, class: "goal-label", "dominant-baseline": "central",
    }, labelLayer);
    goalLabel.textContent = o.id;
    const label = el("text", { "font-size": FONT, fill: "#111", class: "label", "dominant-baseline": "central" }, labelLayer);
    label.textContent = o.id;
    return { o, i, goal, body, shadow, shape, goalLabel, label };
  });
  const target = el("g", { class: "buffer-target", display: "none", "pointer-events": "none" }, world);
  const targetShapes = D.objects.map((o) =>
    shapeEl(o, target, {
      fill: "none", stroke: "#222", "stroke-width": SW, "stroke-dasharray": "0 " + 2 * SW,
      "stroke-linecap": "round", display: "none",
    }));

  // The arms' end effectors (with a schedule): a ring in the arm's colour at its home, on the
  // object it carries, at its last place point, and on its way home after a retreat.
  const armMarks = A ? A.homes.map((h, a) => {
    const g = el("g", { class: "arm-mark", "data-arm": a, "pointer-events": "none" }, airLayer);
    el("circle", { r: 0.014 * M, fill: "none", stroke: A.colours[a], "stroke-width": 2 * SW }, g);
    el("path", { d: "M" + -0.02 * M + " 0H" + 0.02 * M + "M0 " + -0.02 * M + "V" + 0.02 * M, stroke: A.colours[a], "stroke-width": SW }, g);
    return g;
  }) : [];
  let armPos = [], retreatFrames = 0;
  // Where the arms are once the first k actions are made (the motion model of trlb::arms):
  // home at first, then at an action's place point, or home again after its retreat.
  function armsAt(k) {
    if (!A) return;
    armPos = A.homes.map((h) => h.slice());
    for (let j = 0; j < k; j++) {
      const t = A.timing[j];
      if (t[0] < armPos.length) armPos[t[0]] = t[4] ? A.homes[t[0]].slice() : D.actions[j].to.slice(0, 2);
    }
  }
  function drawArms() {
    armMarks.forEach((g, a) => {
      const p = armPos[a];
      g.setAttribute("transform", "translate(" + p[0] + " " + p[1] + ")");
      g.dataset.x = String(p[0]);
      g.dataset.y = String(p[1]);
    });
  }
  const lerp = (p, q, u) => [p[0] + u * (q[0] - p[0]), p[1] + u * (q[1] - p[1])];
  // The one place that turns action k into its arm's motion, at the share t of the action's
  // animation from `from` (where the arm was): to the pick during the lift, then with the
  // object. Hook for hand-to-hand transfers (a per-action kind in the timing, not written
  // yet): their two arms would meet here.
  function armMotion(k, from, pose, t) {
    return t < 0.2 ? lerp(from, before[k], t / 0.2) : [pose[0], pose[1]];
  }
  // A retreat's way home as a share of its action's animation: its time at the arm's speed
  // over the action's own (start to end); 0 without a retreat.
  function retreatShare(k) {
    const t = A && A.timing[k];
    if (!t || !t[4] || !(t[2] > t[1])) return 0;
    const p = D.actions[k].to, h = A.homes[t[0]];
    return Math.hypot(p[0] - h[0], p[1] - h[1]) / A.speeds[t[0]] / (t[2] - t[1]);
  }

  const ganttBars = Array.from(document.querySelectorAll("#gantt-figure rect.bar"));
  // The plan: before[k] is the pose that action k's object leaves.
  const before = [];
  {
    const p = D.objects.map((o) => o.start);
    D.actions.forEach((a) => { before.push(p[a.object]); p[a.object] = a.to; });
  }
  let step = 0, poses = [], atBuffer = [];
  function stateAt(k) {
    poses = D.objects.map((o) => o.start);
    atBuffer = D.objects.map(() => false);
    for (let j = 0; j < k; j++) apply(D.actions[j]);
    armsAt(k);
  }
  function apply(a) {
    poses[a.object] = a.to;
    atBuffer[a.object] = a.kind === "buffer";
  }

  // Drawing. `air` is the object in flight: {object, pose, lift, action}.
  function draw(air) {
    objs.forEach((b) => {
      const i = b.i, flying = air && air.object === i;
      const p = flying ? air.pose : poses[i];
      const k = flying ? 1 + 0.12 * air.lift : 1;
      b.body.setAttribute("transform", poseTransform(p, k, b.o.anchor));
      const buf = atBuffer[i] && !flying;
      b.shape.setAttribute("fill-opacity", buf ? 0.25 : flying ? 0.9 : 0.85);
      if (buf) { b.shape.setAttribute("stroke-dasharray", "0 " + 1.5 * SW); b.shape.setAttribute("stroke-linecap", "round"); }
      else b.shape.removeAttribute("stroke-dasharray");
      const lift = flying ? air.lift : 0;
      b.shadow.setAttribute("fill-opacity", 0.25 * lift);
      b.shadow.setAttribute("transform", "translate(" + 0.01 * M * lift + " " + -0.01 * M * lift + ")");
      const parent = flying ? airLayer : bodyLayer;
      if (b.body.parentNode !== parent) parent.appendChild(b.body);
      const done = !flying && samePose(poses[i], b.o.goal, b.o.shape.kind === "disc");
      b.goal.setAttribute("display", done ? "none" : "inline");
      b.goalLabel.setAttribute("display", done || flying ? "none" : "inline");
      b.body.setAttribute("class", "body " + (flying ? "moving" : buf ? "buffer" : done ? "at-goal" : "start"));
      // With a schedule the object in flight is outlined in the colour of the arm moving it.
      const arm = flying && A ? A.timing[air.k][0] : null;
      b.shape.setAttribute("stroke", arm === null ? b.o.stroke : A.colours[arm]);
      b.shape.setAttribute("stroke-width", arm === null ? SW : 3 * SW);
      const lp = worldPoint(p, b.o.anchor);
      b.label.setAttribute("x", lp[0]);
      b.label.setAttribute("y", H - lp[1]);
    });
    targetShapes.forEach((t, i) => {
      const show = air && air.object === i && air.action.kind === "buffer";
      t.setAttribute("display", show ? "inline" : "none");
      if (show) t.setAttribute("transform", poseTransform(air.action.to, 1, D.objects[i].anchor));
    });
    target.setAttribute("display", air && air.action.kind === "buffer" ? "inline" : "none");
    slider.value = String(step);
    $("step-label").textContent = "step " + step + " of " + n;
    $("current-action").textContent = D.labels[step];
    document.body.dataset.step = String(step);
    const items = $("actions").children;
    for (let j = 0; j < items.length; j++) items[j].classList.toggle("current", j === step - 1);
    // The Gantt chart's bar of the action just made (or in flight).
    const current = air ? air.k : step - 1;
    for (const bar of ganttBars) bar.classList.toggle("current", Number(bar.getAttribute("data-action")) === current);
    drawArms();
    if (step > 0 && items[step - 1] && items[step - 1].scrollIntoView) items[step - 1].scrollIntoView({ block: "nearest" });
  }

  // Motion: lift in the first fifth, travel (eased, the short way round), land in the last.
  function inFlight(from, to, t) {
    const lift = Math.max(0, Math.min(1, t / 0.2, (1 - t) / 0.2));
    let u = Math.max(0, Math.min(1, (t - 0.2) / 0.6));
    u = u * u * (3 - 2 * u);
    let dt = (((to[2] - from[2]) % (2 * Math.PI)) + 2 * Math.PI) % (2 * Math.PI);
    if (dt > Math.PI) dt -= 2 * Math.PI;
    return { pose: [from[0] + u * (to[0] - from[0]), from[1] + u * (to[1] - from[1]), from[2] + u * dt], lift };
  }
  const ACTION_MS = 900;
  let playing = false, anim = null, timer = null;
  function speed() { return Number($("speed").value) || 1; }
  function setPlaying(v) {
    playing = v;
    playBtn.textContent = v ? "Pause" : "Play";
    playBtn.setAttribute("aria-pressed", String(v));
    document.body.dataset.playing = String(v);
  }
  function stopAnimation() {
    if (timer !== null) clearTimeout(timer);
    timer = null;
    anim = null;
  }
  function startAction() {
    armsAt(step);
    // (A file naming an arm the robot does not have is drawn without its ring.)
    const arm = A && A.timing[step][0] < armPos.length ? A.timing[step][0] : null;
    anim = { k: step, t0: performance.now(), arm, from: arm === null ? null : armPos[arm].slice(), back: null };
    tick();
  }
  function tick() {
    timer = null;
    if (!anim) return;
    const t = (performance.now() - anim.t0) / (ACTION_MS / speed());
    if (t >= 1 && anim.back === null) {
      // Landed: the step is made; a retreat then takes the arm home at its speed.
      apply(D.actions[step]);
      step += 1;
      anim.back = retreatShare(anim.k);
    }
    if (anim.back !== null) {
      const u = anim.back > 0 && anim.arm !== null ? (t - 1) / anim.back : 1;
      if (u >= 1) {
        anim = null;
        armsAt(step);
        draw(null);
        if (playing && step < n) startAction();
        else setPlaying(false);
        return;
      }
      armPos[anim.arm] = lerp(D.actions[anim.k].to, A.homes[anim.arm], u);
      retreatFrames += 1;
      draw(null);
      timer = setTimeout(tick, 30);
      return;
    }
    const a = D.actions[anim.k];
    const f = inFlight(before[anim.k], a.to, t);
    if (anim.arm !== null) armPos[anim.arm] = armMotion(anim.k, anim.from, f.pose, t);
    draw({ object: a.object, pose: f.pose, lift: f.lift, action: a, k: anim.k });
    timer = setTimeout(tick, 30);
  }
  // Jumps to step k, pausing; an action in flight is abandoned (it lands where it started).
  function goTo(k) {
    stopAnimation();
    setPlaying(false);
    k = Math.max(0, Math.min(n, k));
    if (k === step + 1) apply(D.actions[step]);
    else if (k !== step) stateAt(k);
    step = k;
    armsAt(step);
    draw(null);
  }
  function togglePlay() {
    if (playing) { goTo(step); return; }
    if (n === 0) return;
    if (step >= n) goTo(0);
    setPlaying(true);
    startAction();
  }
  playBtn.addEventListener("click", togglePlay);
  $("next").addEventListener("click", () => goTo(step + 1));
  $("prev").addEventListener("click", () => goTo(step - 1));
  $("first").addEventListener("click", () => goTo(0));
  $("last").addEventListener("click", () => goTo(n));
  slider.max = String(n);
  slider.addEventListener("input", () => goTo(Number(slider.value)));
  document.addEventListener("keydown", (ev) => {
    if (ev.target === slider || ev.target.tagName === "SELECT") return;
    if (ev.key === " ") { ev.preventDefault(); togglePlay(); }
    else if (ev.key === "ArrowRight") goTo(step + 1);
    else if (ev.key === "ArrowLeft") goTo(step - 1);
    else if (ev.key === "Home") goTo(0);
    else if (ev.key === "End") goTo(n);
  });

  // Side panel: the report (written by trlb_io::figures in Rust: the page only places it),
  // the anytime chart, the raw statistics behind "details", and the list of actions.
  const R = D.report;
  $("headline").textContent = R.headline;
  if (R.schedule) {
    $("schedule-line").textContent = R.schedule;
    $("schedule-line").hidden = false;
  }
  if (A) {
    const legend = $("arm-legend");
    A.colours.forEach((c, a) => {
      const sw = document.createElement("span");
      sw.className = "swatch arm";
      sw.style.background = c;
      legend.append(sw, " arm " + a);
    });
    legend.hidden = false;
  }
  $("planning").textContent = R.planning;
  const stats = $("stats");
  function row(k, v) {
    const tr = document.createElement("tr");
    const a = document.createElement("td"), b = document.createElement("td");
    a.textContent = k;
    b.textContent = typeof v === "object" && v !== null ? JSON.stringify(v) : String(v);
    tr.append(a, b);
    stats.appendChild(tr);
  }
  row("unit", R.unit === null ? "none given (render --unit)" : R.unit);
  if (D.stats && typeof D.stats === "object") {
    for (const k of Object.keys(D.stats)) {
      // A time the instance cannot give (no unit, no speed) is not shown, even when an
      // older plan file recorded one from the placeholder speed.
      if (k === "execution_time_s" && !R.timeKnown) row(k, "not known (no unit or speed)");
      else row(k, D.stats[k]);
    }
  } else {
    row("actions", D.counted.actions);
    row("buffers", D.counted.buffers);
    row("note", n ? "the plan file has no stats" : "no plan: the instance alone");
  }
  // The anytime chart: the best plan's actions as a step line over the run, the lower bound
  // dashed. Plot area 40..290 x 10..100 of a 300 x 130 view box.
  function chart(c) {
    const svg = $("anytime");
    const x0 = 40, x1 = 290, y0 = 100, y1 = 10;
    const pts = c.points;
    const end = Math.max(c.end, pts[pts.length - 1][0], 1e-9);
    let top = pts[0][1], bottom = pts[pts.length - 1][1];
    if (c.lowerBound !== null) bottom = Math.min(bottom, c.lowerBound);
    if (top === bottom) { top += 1; bottom = Math.max(0, bottom - 1); }
    const X = (t) => x0 + ((x1 - x0) * t) / end;
    const Y = (a) => y0 - ((y0 - y1) * (a - bottom)) / (top - bottom);
    const axis = { stroke: "#888", "stroke-width": 1 };
    el("line", Object.assign({ x1: x0, y1: y0, x2: x1, y2: y0 }, axis), svg);
    el("line", Object.assign({ x1: x0, y1: y0, x2: x0, y2: y1 }, axis), svg);
    if (c.lowerBound !== null) {
      el("line", { x1: x0, y1: Y(c.lowerBound), x2: x1, y2: Y(c.lowerBound), stroke: "#2a7a2a",
        "stroke-width": 1.2, "stroke-dasharray": "4 3", class: "lower-bound" }, svg);
    }
    let d = "M " + X(pts[0][0]) + " " + Y(pts[0][1]);
    for (let k = 1; k < pts.length; k++) d += " H " + X(pts[k][0]) + " V " + Y(pts[k][1]);
    d += " H " + X(end);
    el("path", { d, fill: "none", stroke: "#24466f", "stroke-width": 1.8, class: "best" }, svg);
    pts.forEach((p, k) => {
      const dot = el("circle", { cx: X(p[0]), cy: Y(p[1]), r: 2.6, fill: "#24466f", class: "improvement" }, svg);
      el("title", {}, dot).textContent = c.labels[k];
    });
    const text = (x, y, s, anchor) => {
      const t = el("text", { x, y, "font-size": 9, fill: "#444", "text-anchor": anchor || "start",
        "font-family": "DejaVu Sans, Arial, sans-serif" }, svg);
      t.textContent = s;
    };
    text(x0 - 4, Y(top) + 3, String(top), "end");
    text(x0 - 4, Y(bottom) + 3, String(bottom), "end");
    text(x0, y0 + 12, "0 s", "start");
    text(x1, y0 + 12, c.endLabel, "end");
    $("anytime-figure").hidden = false;
  }
  if (R.chart) chart(R.chart);
  const list = $("actions");
  D.actions.forEach((a, j) => {
    const li = document.createElement("li");
    li.textContent = "object " + D.objects[a.object].id + " to " + a.kind;
    li.className = a.kind;
    if (A) {
      const t = A.timing[j];
      li.textContent += " · arm " + t[0] + (t[3] ? " · handoff" : "");
      li.classList.add("arm");
      li.style.borderLeftColor = A.colours[t[0]];
      li.dataset.arm = String(t[0]);
    }
    li.addEventListener("click", () => goTo(j + 1));
    list.appendChild(li);
  });

  stateAt(0);
  draw(null);
  window.trlbPlayer = { get step() { return step; }, get playing() { return playing; }, goTo, n,
    get retreatFrames() { return retreatFrames; }, arms: () => armPos.map((p) => p.slice()) };

  // Test hook: "#selftest" plays, pauses and steps, then writes what it saw into #test-log.
  async function selfTest() {
    const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
    const snap = () => ({
      step, playing, text: $("current-action").textContent, slider: Number(slider.value),
      classes: objs.map((b) => b.body.getAttribute("class")),
    });
    const out = { n };
    out.initial = snap();
    playBtn.click();
    out.playingAfterClick = playing;
    const t0 = performance.now();
    // "play=K": play K steps (default 2) before pausing.
    const plays = /play=([0-9]+)/.exec(location.hash);
    const k = Math.min(plays ? Number(plays[1]) : 2, n);
    while (step < k && performance.now() - t0 < 60000) await sleep(20);
    playBtn.click();
    out.afterPlay = snap();
    $("next").click();
    out.afterNext = snap();
    $("prev").click();
    $("prev").click();
    out.afterBack = snap();
    slider.value = String(n);
    slider.dispatchEvent(new Event("input", { bubbles: true }));
    out.afterSlider = snap();
    // "probe=x,y;x,y" (workspace coordinates): which object's footprint the browser hit-tests
    // there, through its own transforms (null: none).
    const probe = /probe=([-0-9.,;e]+)/.exec(location.hash);
    if (probe) {
      const m = world.getScreenCTM();
      out.probes = probe[1].split(";").map((xy) => {
        const [x, y] = xy.split(",").map(Number);
        const q = new DOMPoint(x, y).matrixTransform(m);
        const e = document.elementFromPoint(q.x, q.y);
        const g = e && e.closest("g.body");
        return g ? Number(g.getAttribute("data-id")) : null;
      });
    }
    out.headline = $("headline").textContent;
    out.chartPoints = $("anytime").querySelectorAll("circle.improvement").length;
    out.ganttBars = ganttBars.length;
    out.currentBars = ganttBars.filter((b) => b.classList.contains("current")).map((b) => Number(b.getAttribute("data-action")));
    out.armLegend = $("arm-legend").hidden ? null : $("arm-legend").textContent.trim();
    // Frames drawn with an arm on its way home after a retreat, while playing above.
    out.retreatFrames = retreatFrames;
    out.armMarks = armMarks.map((g) => [Number(g.dataset.x), Number(g.dataset.y)]);
    out.errors = window.trlbErrors.slice();
    $("test-log").textContent = JSON.stringify(out);
    document.body.dataset.selftest = "done";
  }
  if (location.hash.indexOf("selftest") >= 0) {
    selfTest().catch((e) => trlbError("self-test: " + e));
  }
})();
