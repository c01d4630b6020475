// The catlas viewer (docs/render.md, "The viewer"). Every number it shows
// comes from the page's data, which catlas computed with the monitor's
// replay; this script only looks numbers up, interpolates positions between
// two time steps and draws.
(function () {
  "use strict";
  var data = JSON.parse(document.getElementById("catlas-data").textContent);
  var NS = "http://www.w3.org/2000/svg";
  var K = data.horizon;
  var H = data.resources.length;
  function $(id) { return document.getElementById(id); }
  function el(tag, attrs, parent) {
    var e = document.createElementNS(NS, tag);
    for (var a in attrs) e.setAttribute(a, attrs[a]);
    if (parent) parent.appendChild(e);
    return e;
  }
  function fmt(x) {
    if (x === null || x === undefined) return "\u2013";
    if (typeof x !== "number") return String(x);
    if (x === 0) return "0";
    var a = Math.abs(x);
    return a >= 1000 || a < 0.001 ? x.toPrecision(4) : String(+x.toFixed(3));
  }
  function amounts(v, all) {  // {resource: amount}: every one, or the non-zero
    var o = {};
    for (var h = 0; h < H; ++h)
      if (all || Math.abs(v[h]) > 1e-12) o[data.resources[h].name] = v[h];
    return o;
  }
  function amountsText(v) {
    var parts = [];
    for (var h = 0; h < H; ++h)
      if (Math.abs(v[h]) > 1e-12) parts.push(fmt(v[h]) + " " + data.resources[h].name);
    return parts.length ? parts.join(", ") : "nothing";
  }
  var zero = [];
  for (var h0 = 0; h0 < H; ++h0) zero.push(0);
  // A change list [[k, value], ...] (ascending k) as one value per step.
  function expand(changes) {
    var out = new Array(K + 1), j = 0, cur = zero;
    for (var k = 0; k <= K; ++k) {
      while (j < changes.length && changes[j][0] <= k) cur = changes[j++][1];
      out[k] = cur;
    }
    return out;
  }
  function prepare(layer) {
    if (!layer || layer.ready) return layer;
    layer.robots.forEach(function (r) { r.loads = expand(r.load); });
    layer.stockAt = {};
    for (var q in layer.stocks) layer.stockAt[q] = expand(layer.stocks[q]);
    layer.ready = true;
    return layer;
  }
  function stateName(q) { return data.states[q].id; }
  function where(p) {
    if (p === null || p === undefined) return "nowhere";
    return typeof p === "number" ? "at " + stateName(p)
                                 : "on " + stateName(p[0]) + "->" + stateName(p[1]);
  }

  var base = $("base"), overlay = $("overlay");
  var statePolys = Array.prototype.slice.call(base.querySelectorAll("polygon.state"));
  var gOmega = el("g", {"class": "omega-layer"}, overlay);
  var gClaims = el("g", {"class": "claims"}, overlay);
  var gPaths = el("g", {"class": "paths"}, overlay);
  var gStocks = el("g", {"class": "stocks"}, overlay);
  var gParts = el("g", {"class": "partings"}, overlay);
  var gGhosts = el("g", {"class": "ghosts"}, overlay);
  var gRobots = el("g", {"class": "robots"}, overlay);

  var slider = $("time"), label = $("time-label"), play = $("play");
  var iterSelect = $("iteration"), layerSelect = $("layer");
  var t = 0, playing = false, lastTs = null, step = -1;
  var it = null, main = null, other = null;
  var robotEls = [], ghostEls = [], stockEls = [], partMarks = [];
  var stats = { frames: 0, drawMs: 0, maxDrawMs: 0, started: 0 };

  function layerNames() {
    var names = [];
    if (it.layers.executed) names.push("executed");
    if (it.layers.planned) names.push("planned");
    return names;
  }
  function chooseLayers() {
    var names = layerNames();
    var want = layerSelect ? layerSelect.value : names[0];
    if (names.indexOf(want) < 0) want = names[0];
    main = want ? prepare(it.layers[want]) : null;
    var rest = names.filter(function (n) { return n !== want; });
    other = rest.length ? prepare(it.layers[rest[0]]) : null;
    if (layerSelect) {
      Array.prototype.forEach.call(layerSelect.options, function (o) {
        o.disabled = names.indexOf(o.value) < 0;
      });
      layerSelect.value = want || layerSelect.value;
    }
  }

  function robotElement(r, ghost) {
    var color = data.classes[r.cls].color;
    var g = el("g", {"class": ghost ? "ghost" : "robot", "data-class": data.classes[r.cls].name});
    g.setAttribute(ghost ? "data-ghost-robot" : "data-robot", r.id);
    if (ghost) {
      el("circle", {r: data.radius + 1.5, fill: "none", stroke: color, "stroke-width": 1.4,
                    "stroke-dasharray": "2 1.5"}, g);
    } else {
      el("circle", {r: data.radius, fill: color, stroke: "white", "stroke-width": 1}, g);
      el("rect", {"class": "load", x: data.radius * 0.3, y: -data.radius * 1.6,
                  width: data.radius * 1.3, height: data.radius * 1.3, fill: "#333",
                  stroke: "white", "stroke-width": 0.6, display: "none"}, g);
    }
    g.vRobot = r;
    return g;
  }

  function build() {
    chooseLayers();
    [gRobots, gGhosts, gStocks, gParts, gPaths, gOmega].forEach(function (g) {
      while (g.firstChild) g.removeChild(g.firstChild);
    });
    robotEls = [];
    ghostEls = [];
    stockEls = [];
    partMarks = [];
    if (main) main.robots.forEach(function (r) { robotEls.push(gRobots.appendChild(robotElement(r, false))); });
    if (other) other.robots.forEach(function (r) { ghostEls.push(gGhosts.appendChild(robotElement(r, true))); });
    data.stock_cells.forEach(function (cell) {
      var g = el("g", {"class": "stock", "data-state-stock": stateName(cell.q)}, gStocks);
      g.vCell = cell;
      g.bars = cell.bars.map(function (b, h) {
        return el("rect", {x: b[0], width: b[1], y: cell.base, height: 0,
                           fill: data.resources[h].color, stroke: "#333", "stroke-width": 0.4}, g);
      });
      g.labels = cell.labels ? cell.labels.map(function (p) {
        return el("text", {x: p[0], y: p[1], "font-size": 8, fill: "#222"}, g);
      }) : null;
      stockEls.push(g);
    });
    // Ω of the iteration: shading, darker = larger.
    if (it.omega && it.omega_max > 0) {
      it.omega.forEach(function (v, q) {
        if (!(v > 0) || data.states[q].impassable) return;
        el("polygon", {points: statePolys[q].getAttribute("points"), fill: "#4b2a8a",
                       "fill-opacity": 0.7 * v / it.omega_max, "pointer-events": "none"}, gOmega);
      });
    }
    // The trajectories of the main plan, through the drawn positions.
    if (main) main.robots.forEach(function (r) {
      var pts = [];
      for (var k = 0; k <= K; ++k) pts.push(r.xy[2 * k] + "," + r.xy[2 * k + 1]);
      el("polyline", {points: pts.join(" "), fill: "none", stroke: data.classes[r.cls].color,
                      "stroke-width": 1.2, "stroke-opacity": 0.55}, gPaths);
    });
    // Where the executed plan parts from the planned one.
    var marks = $("marks");
    marks.innerHTML = "";
    (it.partings || []).forEach(function (p) {
      var m = el("g", {"class": "part", "data-part-robot": p.robot, transform: "translate(" + p.xy[0] + " " + p.xy[1] + ")"}, gParts);
      var s = data.radius + 3;
      el("path", {d: "M" + -s + " " + -s + "L" + s + " " + s + "M" + -s + " " + s + "L" + s + " " + -s,
                  stroke: "#d62728", "stroke-width": 2.2}, m);
      m.vPart = p;
      m.style.display = "none";  // shown once the robot has parted
      partMarks.push(m);
      var tick = document.createElement("span");
      tick.style.left = (K > 0 ? 100 * p.t / K : 0) + "%";
      tick.title = p.robot + " parts at t=" + p.t;
      marks.appendChild(tick);
    });
    applyVisibility();
    sidePanels();
    step = -1;
    draw(t);
  }

  function applyVisibility() {
    gGhosts.style.display = $("show-other") && $("show-other").checked ? "" : "none";
    gPaths.style.display = $("show-paths") && $("show-paths").checked ? "" : "none";
    gOmega.style.display = $("show-omega") && $("show-omega").checked ? "" : "none";
  }

  function setPositionAttributes(e, p) {
    if (typeof p === "number") {
      e.setAttribute("data-state", stateName(p));
      e.removeAttribute("data-edge");
    } else if (p) {
      e.setAttribute("data-edge", stateName(p[0]) + "->" + stateName(p[1]));
      e.removeAttribute("data-state");
    } else {
      e.removeAttribute("data-state");
      e.removeAttribute("data-edge");
    }
  }

  // What changes only with the time step: attributes, stocks, claims.
  function drawStep(k) {
    partMarks.forEach(function (m) { m.style.display = k >= m.vPart.t ? "" : "none"; });
    robotEls.forEach(function (e) {
      var r = e.vRobot, load = r.loads[k];
      setPositionAttributes(e, r.pos[k]);
      e.setAttribute("data-load", JSON.stringify(amounts(load, false)));
      var carrying = false, top = 0;
      for (var h = 0; h < H; ++h) if (load[h] > load[top]) top = h;
      for (var h2 = 0; h2 < H; ++h2) carrying = carrying || load[h2] > 1e-12;
      var badge = e.lastChild;
      badge.setAttribute("display", carrying ? "inline" : "none");
      if (carrying) badge.setAttribute("fill", data.resources[top].color);
      e.style.display = r.pos[k] === null ? "none" : "";
    });
    ghostEls.forEach(function (e) {
      var r = e.vRobot;
      setPositionAttributes(e, r.pos[k]);
      e.setAttribute("data-load", JSON.stringify(amounts(r.loads[k], false)));
      e.style.display = r.pos[k] === null ? "none" : "";
    });
    stockEls.forEach(function (g) {
      var q = g.vCell.q, series = main && main.stockAt[q];
      var v = series ? series[k] : zero;
      g.setAttribute("data-stocks", JSON.stringify(amounts(v, true)));
      var line = 0;
      for (var h = 0; h < H; ++h) {
        var bar = data.stock_max > 0 ? Math.max(v[h], 0) / data.stock_max * g.vCell.full : 0;
        g.bars[h].setAttribute("y", g.vCell.base - bar);
        g.bars[h].setAttribute("height", bar);
        if (g.labels) g.labels[h].textContent = "";
        if (g.labels && Math.abs(v[h]) >= 5e-4)
          g.labels[line++].textContent = data.resources[h].name + " " + fmt(v[h]);
      }
    });
    // The regions of the claims running at k, with their credit.
    while (gClaims.firstChild) gClaims.removeChild(gClaims.firstChild);
    var running = [];
    if (main) main.claims.forEach(function (c) {
      if (!c.valid || k < c.t || k > c.t + c.d) return;
      running.push(c);
      var color = data.task_colors[c.task % data.task_colors.length];
      c.region.forEach(function (q) {
        el("polygon", {"class": "claim", "data-task": c.task, points: statePolys[q].getAttribute("points"),
                       fill: color, "fill-opacity": 0.22, stroke: color, "stroke-width": 2.5,
                       "stroke-dasharray": "5 3"}, gClaims);
      });
      if (c.region.length) {
        var b = data.states[c.region[0]].b;
        el("text", {"class": "credit", x: b[2] - 2, y: b[1] + 10, "text-anchor": "end",
                    "font-size": 9, "font-weight": "bold", fill: "#111", stroke: "white",
                    "stroke-width": 3, "paint-order": "stroke"}, gClaims).textContent = fmt(c.counted);
      }
    });
    var list = $("claims-now");
    list.innerHTML = "";
    running.forEach(function (c) {
      var li = document.createElement("li");
      li.innerHTML = '<span class="swatch"></span>';
      li.firstChild.style.background = data.task_colors[c.task % data.task_colors.length];
      li.appendChild(document.createTextNode("task " + c.task + " " + c.label + ", t=" + c.t + ".." +
          (c.t + c.d) + ": credit " + fmt(c.counted) + " (claimed " + fmt(c.claimed) + ")"));
      list.appendChild(li);
    });
    if (!running.length) list.innerHTML = '<li class="muted">none at this time</li>';
  }

  function placeAll(els, k, f) {
    for (var i = 0; i < els.length; ++i) {
      var xy = els[i].vRobot.xy, k1 = Math.min(k + 1, K);
      var x = xy[2 * k] + (xy[2 * k1] - xy[2 * k]) * f;
      var y = xy[2 * k + 1] + (xy[2 * k1 + 1] - xy[2 * k + 1]) * f;
      els[i].setAttribute("transform", "translate(" + x.toFixed(1) + " " + y.toFixed(1) + ")");
    }
  }

  function draw(time) {
    var t0 = performance.now();
    var k = Math.min(Math.floor(time + 1e-9), K), f = Math.max(0, Math.min(1, time - k));
    if (k !== step) {
      step = k;
      slider.value = k;
      label.textContent = "t = " + k + " / " + K;
      drawStep(k);
      if (tipTarget) showTip(tipTarget, null);
    }
    placeAll(robotEls, k, f);
    placeAll(ghostEls, k, f);
    var ms = performance.now() - t0;
    stats.drawMs += ms;
    stats.maxDrawMs = Math.max(stats.maxDrawMs, ms);
  }

  function speed() { return +$("speed").value; }
  function frame(ts) {
    if (!playing) return;
    if (lastTs !== null) t += (ts - lastTs) / 1000 * speed();
    lastTs = ts;
    if (t >= K) { t = K; setPlaying(false); }
    stats.frames++;
    draw(t);
    if (playing) requestAnimationFrame(frame);
  }
  function setPlaying(on) {
    if (on && t >= K) t = 0;
    playing = on;
    play.textContent = on ? "\u275a\u275a pause" : "\u25b6 play";
    lastTs = null;
    if (on) requestAnimationFrame(frame);
  }

  // Side panels: the iteration's figures, the replay's verdict, partings.
  function row(name, value) {
    return "<tr><th>" + name + "</th><td>" + value + "</td></tr>";
  }
  function esc(s) {
    return String(s).replace(/[&<>"]/g, function (c) {
      return {"&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;"}[c];
    });
  }
  function sidePanels() {
    var html = "<table>";
    var fig = it.figures || {};
    Object.keys(fig).forEach(function (key) {
      var v = fig[key];
      if (v !== null && typeof v === "object") {
        var parts = Object.keys(v).map(function (h) { return esc(h) + " " + fmt(v[h]); });
        v = parts.join(", ");
      } else {
        v = esc(fmt(v));
      }
      html += row(esc(key.replace(/_/g, " ")), v);
    });
    ["planned", "executed"].forEach(function (n) {
      var l = it.layers[n];
      if (!l) return;
      html += row("replayed J_sat (" + n + ")", fmt(l.satisfaction) + (l.feasible ? "" :
          ' <span class="muted">(' + l.violation_count + " violations)</span>"));
    });
    $("figures").innerHTML = html + "</table>";
    var parts = it.partings || [];
    var box = $("partings");
    box.innerHTML = "";
    if (!(it.layers.planned && it.layers.executed)) {
      box.innerHTML = '<li class="muted">one plan only</li>';
    } else if (!parts.length) {
      box.innerHTML = '<li class="muted">executed as planned</li>';
    }
    parts.forEach(function (p) {
      var li = document.createElement("li");
      var b = document.createElement("button");
      b.className = "jump";
      b.textContent = "t=" + p.t;
      b.addEventListener("click", function () { setPlaying(false); t = p.t; draw(t); });
      li.appendChild(b);
      li.appendChild(document.createTextNode(" " + p.robot + ": " + p.what));
      box.appendChild(li);
    });
  }

  // Hover: a robot, a stock or a state shows its numbers at the time step.
  var tip = $("tooltip"), tipTarget = null;
  function stateText(q) {
    var s = data.states[q], lines = [s.id + (s.labels.length ? " (" + s.labels.join(", ") + ")" : "")];
    if (main && main.stockAt[q]) lines.push("stocks: " + amountsText(main.stockAt[q][step]));
    if (other && other.stockAt[q]) lines.push(other.name + " stocks: " + amountsText(other.stockAt[q][step]));
    if (it.belief) lines.push("belief: " + amountsText(it.belief[q] || zero));
    if (it.omega) lines.push("\u03a9 " + fmt(it.omega[q]));
    return lines.join("\n");
  }
  function robotText(r, layer, rival) {
    var lines = [r.id + " (class " + data.classes[r.cls].name + ", " + layer.name + ")",
                 where(r.pos[step]) + ", carries " + amountsText(r.loads[step])];
    if (rival) {
      var o = rival.robots.filter(function (x) { return x.id === r.id; })[0];
      if (o) lines.push(rival.name + ": " + where(o.pos[step]) + ", carries " + amountsText(o.loads[step]));
    }
    return lines.join("\n");
  }
  function showTip(target, ev) {
    var text = "";
    if (target.vRobot && target.classList.contains("robot")) text = robotText(target.vRobot, main, other);
    else if (target.vRobot) text = robotText(target.vRobot, other, main);
    else if (target.vCell) text = stateText(target.vCell.q);
    else if (target.vPart) text = target.vPart.robot + " parts from the plan at t=" + target.vPart.t + ":\n" + target.vPart.what;
    else if (target.vState !== undefined) text = stateText(target.vState);
    tip.textContent = text;
    tip.style.display = text ? "block" : "none";
    if (ev) {
      tip.style.left = ev.clientX + 14 + "px";
      tip.style.top = ev.clientY + 12 + "px";
    }
  }
  statePolys.forEach(function (p, q) { p.vState = q; });
  // Elements carry what they show as expandos named v*: no DOM property
  // (Element.part is one) has such a name.
  function hover(ev) {
    var e = ev.target;
    while (e && e !== document && !(e.vRobot || e.vCell || e.vPart || e.vState !== undefined)) e = e.parentNode;
    tipTarget = e && e !== document ? e : null;
    if (tipTarget) showTip(tipTarget, ev);
    else tip.style.display = "none";
  }
  $("map-wrap").addEventListener("mousemove", hover);
  $("map-wrap").addEventListener("mouseleave", function () { tipTarget = null; tip.style.display = "none"; });

  // Controls.
  slider.addEventListener("input", function () { t = +slider.value; draw(t); });
  play.addEventListener("click", function () { setPlaying(!playing); });
  $("step-back").addEventListener("click", function () { setPlaying(false); t = Math.max(0, Math.ceil(t) - 1); draw(t); });
  $("step-forward").addEventListener("click", function () { setPlaying(false); t = Math.min(K, Math.floor(t) + 1); draw(t); });
  ["show-other", "show-paths", "show-omega"].forEach(function (id) {
    if ($(id)) $(id).addEventListener("change", applyVisibility);
  });
  if (layerSelect) layerSelect.addEventListener("change", build);
  function selectIteration(i) {
    it = data.iterations[i];
    $("iteration-label").textContent = it.label;
    build();
  }
  if (iterSelect) iterSelect.addEventListener("change", function () { selectIteration(+iterSelect.value); });
  document.addEventListener("keydown", function (ev) {
    if (ev.target && (ev.target.tagName === "SELECT" || ev.target.tagName === "INPUT" && ev.target.type !== "range")) return;
    if (ev.key === " ") { ev.preventDefault(); setPlaying(!playing); }
  });

  selectIteration(iterSelect ? +iterSelect.value : 0);
  window.catlasViewer = {
    get time() { return t; },
    get playing() { return playing; },
    stats: stats,
    play: function () { setPlaying(true); },
    pause: function () { setPlaying(false); },
    seek: function (time) { t = Math.max(0, Math.min(K, time)); draw(t); }
  };
  window.catlasViewer.readyAt = performance.now();
  document.documentElement.setAttribute("data-ready", "true");
})();
