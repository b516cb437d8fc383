// The report's 3-D view of the whole program, hand-written on a Canvas 2-D: the library's
// overview (the JSON in #view-data) drawn in perspective-free projection, turned by a drag,
// zoomed by the wheel, a point's lines and values on hover or click, and the machine's stick
// figure moved along the plan by the time slider. Without JavaScript the static figure stays.
(function () {
  "use strict";
  var source = document.getElementById("view-data");
  var canvas = document.getElementById("view-canvas");
  if (!source || !canvas || !canvas.getContext) return;
  var D = JSON.parse(source.textContent);
  var ctx = canvas.getContext("2d");
  var tipBox = document.getElementById("view-tip");
  var modeBox = document.getElementById("view-mode");
  var slider = document.getElementById("view-time");
  var timeText = document.getElementById("view-t");
  var legend = document.getElementById("view-legend");
  var P = D.path || [];
  var T = D.timeline;
  var B = T ? T.buckets : [];
  var F = T ? T.figures : [];
  var marks = D.marks || [];

  document.getElementById("view-static").hidden = true;
  document.getElementById("view-live").hidden = false;

  // The centre and size of what is drawn: the path (the wheel zooms out to the machine).
  var lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  function grow(p) {
    for (var i = 0; i < 3; i++) { lo[i] = Math.min(lo[i], p[i]); hi[i] = Math.max(hi[i], p[i]); }
  }
  P.forEach(function (p) { grow(p.p); });
  var boxLo = lo.slice(), boxHi = hi.slice();
  if (!isFinite(lo[0])) { lo = [0, 0, 0]; hi = [1, 1, 1]; boxLo = lo; boxHi = hi; }
  var centre = [0, 1, 2].map(function (i) { return (lo[i] + hi[i]) / 2; });
  var radius = Math.max(1, Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) / 2);

  // Corner k of the path's bounding box: bit i takes the upper end of axis i.
  function corner(k) { return [0, 1, 2].map(function (i) { return k & (1 << i) ? boxHi[i] : boxLo[i]; }); }

  var view = { yaw: -0.7, pitch: 0.45, zoom: 1, frame: 0, pinned: null };
  var dpr = window.devicePixelRatio || 1;
  var W = 0, H = 0;

  function resize() {
    W = canvas.clientWidth || 800;
    H = canvas.clientHeight || 560;
    canvas.width = Math.round(W * dpr);
    canvas.height = Math.round(H * dpr);
  }

  // {R0} to the screen: turned about z0 by the yaw, tilted by the pitch, the library's up
  // (D.up, along z0 or against it) on top: the TriMule hangs its tool along +z0, so its base
  // is drawn on top, z0 downward; a table machine's spindle is above its table, z up.
  var zDown = !(D.up && D.up[2] > 0);
  function project(p) {
    var x = p[0] - centre[0], y = p[1] - centre[1], z = zDown ? p[2] - centre[2] : centre[2] - p[2];
    var cy = Math.cos(view.yaw), sy = Math.sin(view.yaw);
    var cp = Math.cos(view.pitch), sp = Math.sin(view.pitch);
    var a = cy * x + sy * y, b = -sy * x + cy * y;
    var s = view.zoom * 0.45 * Math.min(W, H) / radius;
    return [W / 2 + s * a, H / 2 + s * (z * cp - b * sp)];
  }

  // Blue (far from trouble) to red (at it), through green and orange.
  var STOPS = [[0, 114, 178], [0, 158, 115], [230, 159, 0], [213, 94, 0], [200, 0, 0]];
  function ramp(t) {
    t = Math.max(0, Math.min(1, t)) * (STOPS.length - 1);
    var k = Math.min(STOPS.length - 2, Math.floor(t)), f = t - k;
    var a = STOPS[k], b = STOPS[k + 1];
    return "rgb(" + [0, 1, 2].map(function (i) { return Math.round(a[i] + f * (b[i] - a[i])); }).join(",") + ")";
  }

  var EPS_SCALE = 0.35; // rad: eps at or beyond it is drawn blue
  function limitShare(b) {
    var m = 0;
    for (var j = 0; j < 5; j++) {
      for (var q = 1; q < 3; q++) {
        m = Math.max(m, Math.abs(b.lo[3 * j + q]), Math.abs(b.hi[3 * j + q]));
      }
    }
    return m;
  }
  var maxFeed = 0;
  B.forEach(function (b) { if (b.first.feed_mm_s) maxFeed = Math.max(maxFeed, b.first.feed_mm_s); });

  var MODES = {
    eps: {
      legend: "distance of the tool axis from the singular direction, eps: red at 0, blue at " +
        (EPS_SCALE * 180 / Math.PI).toFixed(0) + " deg or more",
      ends: ["20 deg", "0"],
      colour: function (p) { return p.eps === null ? "rgb(200,0,0)" : ramp(1 - p.eps / EPS_SCALE); }
    },
    range: {
      legend: "largest share of a joint's range: blue at its middle, red at an end",
      ends: ["middle", "end of a range"],
      colour: function (p) { return ramp(p.range_use); }
    },
    limits: {
      legend: "planned motion: largest share of a joint's speed or acceleration limit, blue 0, red 1",
      ends: ["0", "the limit"],
      planned: function (b) { return ramp(limitShare(b)); }
    },
    feed: {
      legend: "planned motion: the tip's mean feed, red 0, blue " + maxFeed.toFixed(1) + " mm/s",
      ends: [maxFeed.toFixed(1) + " mm/s", "0"],
      planned: function (b) { return b.first.feed_mm_s === null ? "#999" : ramp(1 - b.first.feed_mm_s / (maxFeed || 1)); }
    }
  };
  var MARK_COLOURS = {
    singular_domain: "#c00", corrected: "#7b2cbf", domain_left: "#000", slowed: "#e69f00", out_of_reach: "#c00"
  };
  var MARK_WORDS = {
    singular_domain: "singular domain", corrected: "corrected", domain_left: "domain left",
    slowed: "slowed", out_of_reach: "out of reach"
  };

  function lines(first, last) { return first === last ? "line " + first : "lines " + first + "-" + last; }
  function deg(rad) { return (rad * 180 / Math.PI).toFixed(3) + " deg"; }

  function draw() {
    var mode = MODES[modeBox.value] || MODES.eps;
    legend.textContent = mode.legend;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.fillStyle = "#fff";
    ctx.fillRect(0, 0, W, H);
    ctx.lineCap = "round";
    // The machine at the slider's instant, under the path.
    var fig = F[view.frame];
    if (fig) {
      ctx.strokeStyle = "#888";
      ctx.lineWidth = 3;
      fig.lines.forEach(function (l, k) {
        ctx.strokeStyle = k === fig.lines.length - 1 ? "#333" : "#999";
        ctx.beginPath();
        l.forEach(function (p, i) { var s = project(p); if (i) ctx.lineTo(s[0], s[1]); else ctx.moveTo(s[0], s[1]); });
        ctx.stroke();
      });
    }
    // A grid under the path: over its box, across the box's two widest axes, at the far end
    // of the third.
    ctx.lineWidth = 1;
    ctx.strokeStyle = "#e6e6e6";
    var ext = [0, 1, 2].map(function (i) { return boxHi[i] - boxLo[i]; });
    var normal = ext.indexOf(Math.min(ext[0], ext[1], ext[2]));
    var across = [0, 1, 2].filter(function (i) { return i !== normal; });
    for (var g = 0; g <= 10; g++) {
      [[across[0], across[1]], [across[1], across[0]]].forEach(function (d) {
        var a = boxHi.slice(), b = boxHi.slice();
        // Under the path: z's far end is the bottom only when z is drawn downward.
        if (normal === 2 && !zDown) a[2] = b[2] = boxLo[2];
        a[d[0]] = b[d[0]] = boxLo[d[0]] + g / 10 * ext[d[0]];
        a[d[1]] = boxLo[d[1]];
        b[d[1]] = boxHi[d[1]];
        var p = project(a), q = project(b);
        ctx.beginPath(); ctx.moveTo(p[0], p[1]); ctx.lineTo(q[0], q[1]); ctx.stroke();
      });
    }
    // The colour scale, top left.
    for (var c = 0; c < 200; c++) {
      ctx.fillStyle = ramp(c / 199);
      ctx.fillRect(12 + c, 12, 1, 14);
    }
    ctx.fillStyle = "#222";
    ctx.font = "12px sans-serif";
    ctx.fillText(mode.ends[0], 12, 40);
    ctx.fillText(mode.ends[1], 212 - ctx.measureText(mode.ends[1]).width, 40);
    // The path's bounding box, dashed, and the axes of {R0} at its lowest corner.
    ctx.lineWidth = 1;
    ctx.setLineDash([3, 3]);
    ctx.strokeStyle = "#bbb";
    [[0, 1], [0, 2], [0, 4], [1, 3], [1, 5], [2, 3], [2, 6], [3, 7], [4, 5], [4, 6], [5, 7], [6, 7]].forEach(function (e) {
      var a = project(corner(e[0])), b = project(corner(e[1]));
      ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke();
    });
    ctx.setLineDash([]);
    var o = corner(0), axisLength = radius * 0.3;
    ["x0", "y0", "z0"].forEach(function (name, i) {
      var end = o.slice(); end[i] += axisLength;
      var a = project(o), b = project(end);
      ctx.strokeStyle = ctx.fillStyle = ["#c33", "#393", "#36c"][i];
      ctx.lineWidth = 2;
      ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke();
      ctx.font = "12px sans-serif";
      ctx.fillText(name, b[0] + 3, b[1] + 3);
    });
    // The programmed path, rapids dashed.
    ctx.lineWidth = 2.5;
    var prev = null;
    for (var i = 0; i < P.length; i++) {
      var s = project(P[i].p);
      if (prev) {
        ctx.strokeStyle = mode.colour ? mode.colour(P[i]) : "#ccc";
        ctx.setLineDash(P[i].rapid ? [5, 4] : []);
        ctx.beginPath();
        ctx.moveTo(prev[0], prev[1]);
        ctx.lineTo(s[0], s[1]);
        ctx.stroke();
      }
      prev = s;
    }
    ctx.setLineDash([]);
    // The planned tip, coloured by the plan.
    if (mode.planned) {
      ctx.lineWidth = 2.2;
      prev = null;
      B.forEach(function (b) {
        if (!b.first.tip) { prev = null; return; }
        var s = project(b.first.tip);
        if (prev) {
          ctx.strokeStyle = mode.planned(b);
          ctx.beginPath();
          ctx.moveTo(prev[0], prev[1]);
          ctx.lineTo(s[0], s[1]);
          ctx.stroke();
        }
        prev = s;
      });
    }
    // Points out of reach.
    ctx.fillStyle = "#d00";
    P.forEach(function (p) {
      if (!p.reachable) { var s = project(p.p); ctx.beginPath(); ctx.arc(s[0], s[1], 3.5, 0, 7); ctx.fill(); }
    });
    // Marks with their lines; a slowed stretch as a dot (a program can have thousands, whose
    // labels would cover the path: the table of moves that need attention names them).
    ctx.font = "12px sans-serif";
    var placed = {};
    ctx.fillStyle = MARK_COLOURS.slowed;
    marks.forEach(function (m) {
      if (!m.at || m.kind !== "slowed") return;
      var s = project(m.at);
      ctx.fillRect(s[0] - 2, s[1] - 2, 4, 4);
    });
    marks.forEach(function (m) {
      if (!m.at || m.kind === "out_of_reach" || m.kind === "slowed") return;
      var s = project(m.at);
      // Marks at one place: their labels one under the other.
      var key = Math.round(s[0] / 8) + "," + Math.round(s[1] / 8);
      var row = placed[key] = (placed[key] || 0) + 1;
      ctx.strokeStyle = ctx.fillStyle = MARK_COLOURS[m.kind] || "#000";
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      ctx.arc(s[0], s[1], 6, 0, 7);
      ctx.stroke();
      ctx.fillText(MARK_WORDS[m.kind] + ", " + lines(m.first_line, m.last_line), s[0] + 8, s[1] - 22 + 14 * row);
    });
    // The tool tip at the slider's instant.
    if (fig) {
      var tool = fig.lines[fig.lines.length - 1];
      var t = project(tool[tool.length - 1]);
      ctx.fillStyle = "#000";
      ctx.beginPath();
      ctx.arc(t[0], t[1], 4, 0, 7);
      ctx.fill();
      timeText.textContent = "t = " + fig.t.toFixed(2) + " s of " + T.duration_s.toFixed(2) + " s";
    }
  }

  // The path point nearest the mouse, within 10 px.
  function nearest(x, y) {
    var best = null, bestD = 100;
    for (var i = 0; i < P.length; i++) {
      var s = project(P[i].p), d = (s[0] - x) * (s[0] - x) + (s[1] - y) * (s[1] - y);
      if (d < bestD) { bestD = d; best = P[i]; }
    }
    return best;
  }

  function describe(p) {
    var words = [lines(p.first_line, p.last_line)];
    words.push(p.eps === null ? "no inverse kinematics" : "eps " + deg(p.eps));
    words.push("range use " + (100 * p.range_use).toFixed(1) + " %");
    if (!p.reachable) words.push("out of reach");
    if (p.rapid) words.push("after a rapid");
    words.push("x, y, z " + p.p.map(function (v) { return v.toFixed(2); }).join(", ") + " mm");
    return words.join(" · ");
  }

  function show(p) { tipBox.textContent = p ? describe(p) : "Hover over the path for a point's line and values; click to keep it."; }

  var drag = null;
  canvas.addEventListener("mousedown", function (e) { drag = { x: e.clientX, y: e.clientY, moved: false }; });
  window.addEventListener("mouseup", function () { drag = null; });
  canvas.addEventListener("mousemove", function (e) {
    var r = canvas.getBoundingClientRect();
    if (drag) {
      var dx = e.clientX - drag.x, dy = e.clientY - drag.y;
      if (Math.abs(dx) + Math.abs(dy) > 0) drag.moved = true;
      view.yaw += dx * 0.01;
      view.pitch = Math.max(-1.5, Math.min(1.5, view.pitch + dy * 0.01));
      drag.x = e.clientX; drag.y = e.clientY;
      draw();
      return;
    }
    if (!view.pinned) show(nearest(e.clientX - r.left, e.clientY - r.top));
  });
  canvas.addEventListener("click", function (e) {
    var r = canvas.getBoundingClientRect();
    view.pinned = nearest(e.clientX - r.left, e.clientY - r.top);
    show(view.pinned);
  });
  canvas.addEventListener("wheel", function (e) {
    e.preventDefault();
    view.zoom = Math.max(0.2, Math.min(50, view.zoom * Math.exp(-e.deltaY * 0.0015)));
    draw();
  }, { passive: false });
  modeBox.addEventListener("change", draw);
  if (F.length) {
    slider.max = String(F.length - 1);
    slider.addEventListener("input", function () { view.frame = Number(slider.value); draw(); });
  } else {
    slider.disabled = true;
    timeText.textContent = D.plan_error ? "no plan: " + D.plan_error : "no plan";
  }
  window.addEventListener("resize", function () { resize(); draw(); });
  resize();
  show(null);
  draw();

  // Tables marked sortable: a click on a heading sorts by that column (numbers as numbers).
  Array.prototype.forEach.call(document.querySelectorAll("table.sortable"), function (table) {
    var heads = table.querySelectorAll("th");
    Array.prototype.forEach.call(heads, function (th, column) {
      th.style.cursor = "pointer";
      th.title = "sort by this column";
      th.addEventListener("click", function () {
        var body = table.tBodies[0];
        var rows = Array.prototype.slice.call(body.rows);
        var up = th.getAttribute("data-sorted") !== "up";
        Array.prototype.forEach.call(heads, function (h) { h.removeAttribute("data-sorted"); });
        th.setAttribute("data-sorted", up ? "up" : "down");
        function key(row) {
          var cell = row.cells[column];
          var v = cell ? cell.getAttribute("data-key") || cell.textContent : "";
          var n = parseFloat(v);
          return isNaN(n) ? v : n;
        }
        rows.sort(function (a, b) {
          var x = key(a), y = key(b);
          var c = typeof x === "number" && typeof y === "number" ? x - y : String(x).localeCompare(String(y));
          return up ? c : -c;
        });
        rows.forEach(function (row) { body.appendChild(row); });
      });
    });
  });
})();
