#include "master/report/page_assets.hpp"

namespace longjump::report {

std::string_view report_css() {
  return R"css(
body { font-family: sans-serif; margin: 1.5em; color: #222; max-width: 1200px; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 1.6em; } h3 { font-size: 1.05em; }
table { border-collapse: collapse; margin: 0.5em 0; }
td, th { border: 1px solid #ccc; padding: 2px 8px; text-align: left; vertical-align: top; }
.charts { display: flex; flex-wrap: wrap; gap: 8px; }
.figure { margin: 0.6em 0; }
.caption { font-size: 0.9em; color: #555; max-width: 60em; }
.point { fill: #888; }
.point.selected { fill: #d62; stroke: #222; cursor: pointer; }
.point.selected.current { fill: #c00; stroke-width: 2; }
.pick { margin-right: 0.5em; cursor: pointer; }
.pick.current { font-weight: bold; }
.warning { color: #b00; font-weight: bold; }
.ok { color: #070; }
.landing svg { max-width: 100%; height: auto; }
canvas { border: 1px solid #ccc; max-width: 100%; }
pre { background: #f6f6f6; padding: 0.5em; overflow-x: auto; font-size: 0.8em; }
)css";
}

std::string_view report_script() {
  return R"js(
(function () {
  'use strict';
  var STOPS = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  var PALETTE = [];
  for (var p = 0; p < 256; ++p) {
    var u = p / 255 * 4, k = Math.min(3, Math.floor(u)), f = u - k, a = STOPS[k], b = STOPS[k + 1];
    PALETTE.push('rgb(' + Math.round(a[0] + f * (b[0] - a[0])) + ',' +
                 Math.round(a[1] + f * (b[1] - a[1])) + ',' + Math.round(a[2] + f * (b[2] - a[2])) + ')');
  }
  // 6 bytes a disk: x, y (int16, mm), radius (0.1 mm), speed (1/255 of speedScale).
  function decode(text, x0) {
    var bin = atob(text), n = Math.floor(bin.length / 6);
    var d = { x: new Float32Array(n), y: new Float32Array(n), r: new Float32Array(n), s: new Uint8Array(n) };
    function int16(o) { var v = bin.charCodeAt(o) | (bin.charCodeAt(o + 1) << 8); return v >= 32768 ? v - 65536 : v; }
    for (var i = 0; i < n; ++i) {
      var o = 6 * i;
      d.x[i] = x0 + int16(o) / 1000;
      d.y[i] = int16(o + 2) / 1000;
      d.r[i] = bin.charCodeAt(o + 4) / 10000;
      d.s[i] = bin.charCodeAt(o + 5);
    }
    return d;
  }
  function Player(name) {
    var self = this;
    this.data = JSON.parse(document.getElementById('anim-data-' + name).textContent);
    var x0 = this.data.x0;
    this.sand = this.data.sand.map(function (t) { return decode(t, x0); });
    this.marks = this.data.marks.map(function (m) { return { t: m.t, d: decode(m.data, x0) }; });
    this.canvas = document.getElementById('animation-' + name);
    this.slider = document.getElementById('animation-slider-' + name);
    this.button = document.getElementById('animation-play-' + name);
    this.timer = null;
    this.i = 0;
    this.slider.max = String(this.data.frames.length - 1);
    this.slider.addEventListener('input', function () { self.stop(); self.draw(Number(self.slider.value)); });
    this.button.addEventListener('click', function () { if (self.timer) self.stop(); else self.play(); });
    this.draw(0);
  }
  Player.prototype.draw = function (i) {
    var d = this.data, f = d.frames[i], c = this.canvas, g = c.getContext('2d');
    // 4 m of the pit, from below its floor (0.30 m) to above the body's highest point in flight.
    var W = c.width, H = c.height, top = 2.6, bottom = -0.35;
    var scale = Math.min(W / 4.0, H / (top - bottom));
    var cx = 0;
    for (var s = 0; s < d.segments.length; ++s) cx += f.body[3 * s];
    cx /= d.segments.length;
    var left = cx - W / scale / 2;
    function X(x) { return (x - left) * scale; }
    function Y(y) { return (top - y) * scale; }
    g.fillStyle = '#fff';
    g.fillRect(0, 0, W, H);
    g.strokeStyle = '#999';
    g.lineWidth = 1;
    g.beginPath(); g.moveTo(0, Y(0)); g.lineTo(W, Y(0)); g.stroke();
    var drawn = 0;
    function disks(q) {
      for (var k = 0; k < q.x.length; ++k) {
        var px = X(q.x[k]);
        if (px < -5 || px > W + 5) continue;
        g.fillStyle = PALETTE[q.s[k]];
        g.beginPath();
        g.arc(px, Y(q.y[k]), Math.max(0.8, q.r[k] * scale), 0, 2 * Math.PI);
        g.fill();
        ++drawn;
      }
    }
    this.marks.forEach(function (m) { if (m.t <= f.t) disks(m.d); });
    if (f.sand >= 0) disks(this.sand[f.sand]);
    g.strokeStyle = 'rgba(210, 0, 0, 0.85)';
    g.lineCap = 'round';
    d.segments.forEach(function (seg, n) {
      var x = f.body[3 * n], y = f.body[3 * n + 1], a = f.body[3 * n + 2] * Math.PI / 180;
      var ca = Math.cos(a), sa = Math.sin(a);
      g.lineWidth = Math.max(1, 2 * seg.radius * scale);
      g.beginPath();
      g.moveTo(X(x + seg.back * ca), Y(y + seg.back * sa));
      g.lineTo(X(x + seg.front * ca), Y(y + seg.front * sa));
      g.stroke();
    });
    if (d.touched) {
      g.strokeStyle = '#c00';
      g.lineWidth = 1;
      g.setLineDash([6, 4]);
      g.beginPath(); g.moveTo(X(d.mark), Y(2.2)); g.lineTo(X(d.mark), Y(bottom)); g.stroke();
      g.setLineDash([]);
      g.fillStyle = '#c00';
      g.font = '12px sans-serif';
      g.fillText('mark (J1) ' + d.mark.toFixed(3) + ' m', X(d.mark) + 4, Y(2.2) + 12);
    }
    g.fillStyle = '#000';
    g.font = '14px sans-serif';
    g.fillText('t = ' + f.t.toFixed(2) + ' s', 10, 20);
    this.i = i;
    this.slider.value = String(i);
    c.setAttribute('data-frame', String(i));
    c.setAttribute('data-disks-drawn', String(drawn));
  };
  Player.prototype.play = function () {
    var self = this;
    if (this.i >= this.data.frames.length - 1) this.i = 0;
    this.button.textContent = 'Pause';
    this.timer = setInterval(function () {
      if (self.i + 1 >= self.data.frames.length) { self.stop(); return; }
      self.draw(self.i + 1);
    }, 40);
  };
  Player.prototype.stop = function () {
    if (this.timer) clearInterval(this.timer);
    this.timer = null;
    this.button.textContent = 'Play';
  };
  var players = {};
  function show(name) {
    var sections = document.querySelectorAll('section.solution');
    for (var k = 0; k < sections.length; ++k) {
      if (sections[k].id === 'solution-' + name) sections[k].removeAttribute('hidden');
      else sections[k].setAttribute('hidden', 'hidden');
    }
    var picks = document.querySelectorAll('[data-solution]');
    for (var j = 0; j < picks.length; ++j) {
      picks[j].classList.toggle('current', picks[j].getAttribute('data-solution') === name);
    }
    Object.keys(players).forEach(function (n) { players[n].stop(); });
    if (!players[name] && document.getElementById('anim-data-' + name)) players[name] = new Player(name);
  }
  var picks = document.querySelectorAll('[data-solution]');
  for (var j = 0; j < picks.length; ++j) {
    picks[j].addEventListener('click', function () { show(this.getAttribute('data-solution')); });
  }
  var first = document.querySelector('section.solution');
  if (first) show(first.id.substring('solution-'.length));
})();
)js";
}

}  // namespace longjump::report
