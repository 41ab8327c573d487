// samara's rotatable 3-D trajectory views: plain canvas 2-D, no libraries, no network, so
// the report works offline from file://. Data: the JSON in #samara-paths (see views_json).
// When done it writes "ok views=N min_path_pixels=M" (or "error: ...") into #viewer-status.
(function () {
  "use strict";
  var status = document.getElementById("viewer-status");
  var errors = [];
  function report(msg) { errors.push(msg); status.textContent = "error: " + errors.join("; "); }
  window.addEventListener("error", function (e) { report(String(e.message)); });
  var COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                 "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"];
  function tick(v) {
    var s = Math.abs(v) < 1e-12 ? "0" : String(Number(v.toPrecision(3)));
    return s === "-0" ? "0" : s;
  }

  function View(el, d) {
    var cv = el.querySelector("canvas"), ctx = cv.getContext("2d");
    var st = { yaw: 0.6, pitch: 0.35, zoom: 1, on: d.runs.map(function () { return true; }) };
    var self = this;
    // points of each run in the unit box [-1, 1]^3 (axes scaled independently, as the PNG)
    var runs = d.runs.map(function (r) {
      var p = [];
      for (var i = 0; i + 2 < r.q.length; i += 3) {
        p.push([r.q[i] / 4999.5 - 1, r.q[i + 1] / 4999.5 - 1, r.q[i + 2] / 4999.5 - 1]);
      }
      return p;
    });
    function proj(p) {
      var cy = Math.cos(st.yaw), sy = Math.sin(st.yaw), cp = Math.cos(st.pitch), sp = Math.sin(st.pitch);
      var x1 = p[0] * cy - p[1] * sy, y1 = p[0] * sy + p[1] * cy;
      var s = Math.min(cv.width, cv.height) * 0.28 * st.zoom;
      return [cv.width / 2 + s * x1, cv.height / 2 - s * (p[2] * cp + y1 * sp)];
    }
    function line(a, b, colour, width) {
      var pa = proj(a), pb = proj(b);
      ctx.strokeStyle = colour; ctx.lineWidth = width;
      ctx.beginPath(); ctx.moveTo(pa[0], pa[1]); ctx.lineTo(pb[0], pb[1]); ctx.stroke();
    }
    function label(p, text, align) {
      var q = proj(p);
      ctx.textAlign = align || "center";
      ctx.fillText(text, q[0], q[1]);
    }
    function axes() {
      var b = d.box, c, k;
      // the 12 edges of the box
      for (c = 0; c < 8; c++) {
        var p = [c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1];
        for (k = 0; k < 3; k++) {
          if (p[k] < 0) {
            var q = p.slice(); q[k] = 1;
            line(p, q, "#bbb", 1);
          }
        }
      }
      ctx.fillStyle = "#333"; ctx.font = "12px sans-serif";
      var names = ["x (m)", "y (m)", "z (m)"];
      for (k = 0; k < 3; k++) {
        var lo = b[2 * k], hi = b[2 * k + 1];
        // y and z start at their middle tick: their first would sit on the last of
        // another axis, at a corner
        for (var j = k === 0 ? 0 : 1; j <= 2; j++) {
          var u = -1 + j, at = [-1.12, -1.12, -1];
          at[k] = u;
          if (k === 2) { at = [-1.08, 1.08, u]; }
          label(at, tick(lo + (hi - lo) * (u + 1) / 2), k === 2 ? "right" : "center");
        }
        var t = [-1.35, -1.35, -1];
        t[k] = 0;
        if (k === 2) { t = [-1, 1, 1.22]; }
        ctx.font = "bold 13px sans-serif";
        label(t, names[k], "center");
        ctx.font = "12px sans-serif";
      }
    }
    this.draw = function () {
      ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, cv.width, cv.height);
      axes();
      runs.forEach(function (p, i) {
        if (!st.on[i] || p.length < 2) { return; }
        ctx.strokeStyle = COLOURS[i % COLOURS.length]; ctx.lineWidth = 1.5;
        ctx.beginPath();
        var a = proj(p[0]);
        ctx.moveTo(a[0], a[1]);
        for (var j = 1; j < p.length; j++) { a = proj(p[j]); ctx.lineTo(a[0], a[1]); }
        ctx.stroke();
      });
    };
    // coloured pixels: the paths (the box, ticks and labels are grey or black)
    this.pathPixels = function () {
      var px = ctx.getImageData(0, 0, cv.width, cv.height).data, n = 0;
      for (var i = 0; i < px.length; i += 4) {
        if (Math.max(px[i], px[i + 1], px[i + 2]) - Math.min(px[i], px[i + 1], px[i + 2]) > 25) { n++; }
      }
      return n;
    };
    // one toggle per run, and all / none
    var box = el.querySelector(".toggles");
    function button(text, value) {
      var b = document.createElement("button");
      b.textContent = text;
      b.addEventListener("click", function () {
        st.on = st.on.map(function () { return value; });
        box.querySelectorAll("input").forEach(function (c) { c.checked = value; });
        self.draw();
      });
      box.appendChild(b);
    }
    button("all", true); button("none", false);
    d.runs.forEach(function (r, i) {
      var l = document.createElement("label"), c = document.createElement("input"), s = document.createElement("span");
      c.type = "checkbox"; c.checked = true;
      c.addEventListener("change", function () { st.on[i] = c.checked; self.draw(); });
      s.className = "swatch"; s.style.background = COLOURS[i % COLOURS.length];
      l.appendChild(c); l.appendChild(s); l.appendChild(document.createTextNode(r.label));
      box.appendChild(l);
    });
    // drag to rotate, wheel to zoom
    var drag = null;
    cv.addEventListener("pointerdown", function (e) { drag = [e.clientX, e.clientY]; cv.setPointerCapture(e.pointerId); });
    cv.addEventListener("pointerup", function () { drag = null; });
    cv.addEventListener("pointermove", function (e) {
      if (!drag) { return; }
      st.yaw += (e.clientX - drag[0]) * 0.01;
      st.pitch = Math.max(-1.5, Math.min(1.5, st.pitch + (e.clientY - drag[1]) * 0.01));
      drag = [e.clientX, e.clientY];
      self.draw();
    });
    cv.addEventListener("wheel", function (e) {
      e.preventDefault();
      st.zoom = Math.max(0.3, Math.min(5, st.zoom * (e.deltaY < 0 ? 1.1 : 1 / 1.1)));
      self.draw();
    }, { passive: false });
    this.draw();
  }

  try {
    var data = JSON.parse(document.getElementById("samara-paths").textContent);
    var views = [], minPixels = Infinity;
    document.querySelectorAll(".view3d").forEach(function (el) {
      var d = data[el.getAttribute("data-fig")];
      if (!d) { report("no paths for " + el.getAttribute("data-fig")); return; }
      var v = new View(el, d);
      var n = v.pathPixels();
      el.setAttribute("data-path-pixels", String(n));
      minPixels = Math.min(minPixels, n);
      views.push(v);
    });
    if (!errors.length) {
      status.textContent = "ok views=" + views.length + " min_path_pixels=" + (views.length ? minPixels : 0);
    }
  } catch (e) {
    report(String(e && e.message ? e.message : e));
  }
})();
