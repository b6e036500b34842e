// The animated HTML figure (see skeleton_animation.hpp). Every pose is projected here, with the
// still figure's camera and one scale for all panels and frames; the page's script only moves
// line ends to the precomputed pixel positions. User text (title, labels) goes into the page
// escaped, never into the script.
#include "viz/skeleton_animation.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace rc::viz {

namespace {

constexpr double kPanelW = 240, kPanelH = 320;

// Panel poses as a JSON array of frames, each [x0, y0, x1, y1, ...] in panel pixels.
std::string frames_json(const std::vector<const Pose*>& frames, const PoseProjection& cam) {
  std::string s = "[";
  for (size_t f = 0; f < frames.size(); ++f) {
    s += f ? ",[" : "[";
    for (size_t j = 0; j < frames[f]->size(); ++j) {
      const auto [x, y] = cam.to_cell((*frames[f])[j], kPanelW / 2, kPanelH / 2);
      if (j) s += ',';  // appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string
      s += px(x);
      s += ',';
      s += px(y);
    }
    s += "]";
  }
  return s + "]";
}

std::string swatch(const std::string& color, bool shading) {
  std::string s = "<svg width=\"24\" height=\"8\" aria-hidden=\"true\">";
  if (shading) {
    s += "<line x1=\"0\" y1=\"4\" x2=\"12\" y2=\"4\" stroke=\"" + color + "\" stroke-width=\"3\"/>";
    s += "<line x1=\"12\" y1=\"4\" x2=\"24\" y2=\"4\" stroke=\"" + color + "\" stroke-width=\"3\" stroke-opacity=\"" + kLeftOpacity + "\"/>";
  } else {
    s += "<line x1=\"0\" y1=\"4\" x2=\"24\" y2=\"4\" stroke=\"" + color + "\" stroke-width=\"3\"/>";
  }
  return s + "</svg>";
}

constexpr const char* kStyle =
    "body{margin:0;padding:12px;background:#fff;color:#111;font-family:sans-serif}\n"
    "h1{font-size:17px;margin:0 0 10px}\n"
    ".panels{display:flex;flex-wrap:wrap;gap:12px;align-items:flex-start}\n"
    "figure{margin:0;width:240px}\n"
    "figcaption{font-size:13px;min-height:34px;overflow-wrap:anywhere}\n"
    ".panels svg{display:block;border:1px solid #ddd}\n"
    ".controls{margin:12px 0;display:flex;flex-wrap:wrap;gap:10px;align-items:center;font-size:13px}\n"
    ".controls button{width:64px}\n"
    ".controls input{width:360px}\n"
    "#time{min-width:190px;font-variant-numeric:tabular-nums}\n"
    ".legend{display:flex;flex-wrap:wrap;gap:6px 22px;font-size:12px}\n"
    ".legend span{display:inline-flex;align-items:center;gap:6px}\n";

// Runs before the player, so an error anywhere in it is recorded in the DOM for tests.
constexpr const char* kErrorHook =
    "window.addEventListener('error', function (e) { document.body.dataset.error = String(e.message); });\n";

constexpr const char* kPlayer = R"JS(
(function () {
  'use strict';
  const D = JSON.parse(document.getElementById('animation-data').textContent);
  const NS = 'http://www.w3.org/2000/svg';
  const panels = D.panels.map(function (p, i) {
    const svg = document.getElementById('panel' + i);
    const g = svg.querySelector('g');
    const lines = D.bones.map(function (b) {
      const l = document.createElementNS(NS, 'line');
      if (b[2]) l.setAttribute('stroke-opacity', D.leftOpacity);
      g.appendChild(l);
      return l;
    });
    return { p: p, svg: svg, g: g, lines: lines };
  });
  const slider = document.getElementById('slider');
  const button = document.getElementById('play');
  const time = document.getElementById('time');
  let frame = 0, playing = false, start = null, startFrame = 0;

  function show(f) {
    frame = Math.max(0, Math.min(D.frames - 1, Math.floor(f)));
    panels.forEach(function (q) {
      const xy = q.p.xy[Math.min(frame, q.p.xy.length - 1)];
      q.g.setAttribute('stroke', frame < q.p.ownFrom ? D.observedColor : q.p.color);
      D.bones.forEach(function (b, i) {
        const l = q.lines[i];
        l.setAttribute('x1', xy[2 * b[0]]);
        l.setAttribute('y1', xy[2 * b[0] + 1]);
        l.setAttribute('x2', xy[2 * b[1]]);
        l.setAttribute('y2', xy[2 * b[1] + 1]);
      });
    });
    slider.value = String(frame);
    const ms = Math.round((frame - D.zero) * 1000 / D.fps);
    time.textContent = ms + ' ms (frame ' + (frame + 1) + ' of ' + D.frames + ')';
    document.body.dataset.frame = String(frame);
  }
  function tick(now) {
    if (!playing) return;
    if (start === null) { start = now; startFrame = frame; }
    show((startFrame + Math.floor((now - start) * D.fps / 1000)) % D.frames);
    requestAnimationFrame(tick);
  }
  function setPlaying(on) {
    playing = on;
    button.textContent = on ? 'pause' : 'play';
    start = null;
    if (on) requestAnimationFrame(tick);
  }
  function fromHash() {
    const m = /^#frame=(\d+)$/.exec(location.hash);
    if (!m) return false;
    setPlaying(false);
    show(Number(m[1]));
    return true;
  }
  button.addEventListener('click', function () { setPlaying(!playing); });
  slider.addEventListener('input', function () { setPlaying(false); show(Number(slider.value)); });
  window.addEventListener('hashchange', fromHash);
  if (!fromHash()) { show(0); setPlaying(true); }
  document.body.dataset.panels = panels.map(function (q) {
    const r = q.svg.getBoundingClientRect();
    return [r.left, r.top, r.width, r.height].map(Math.round).join(',');
  }).join(';');
  console.log('reschunk viewer: frame ' + frame + ' of ' + D.frames);
})();
)JS";

}  // namespace

std::string render_animation_html(const motion::Skeleton& skeleton, const Animation& a) {
  if (a.observed.empty()) fail("render: the animation has no observed frames");
  if (!(a.fps > 0 && a.fps <= 1000)) fail("render: animation frame rate " + px(a.fps) + " Hz, expected 0 < fps <= 1000");
  for (size_t f = 0; f < a.observed.size(); ++f) check_pose(skeleton, a.observed[f], "observed frame " + std::to_string(f));
  size_t frames = a.observed.size();
  for (const auto& t : a.tracks) {
    if (t.frames.empty()) fail("render: animation panel '" + t.label + "' has no frames");
    for (size_t f = 0; f < t.frames.size(); ++f) check_pose(skeleton, t.frames[f], t.label + " frame " + std::to_string(f));
    frames = std::max(frames, a.observed.size() + t.frames.size());
  }
  const FigureOptions& o = a.style;
  PoseProjection cam(o.azimuth_deg, o.elevation_deg);
  for (const Pose& p : a.observed) cam.include(p);
  for (const auto& t : a.tracks)
    for (const Pose& p : t.frames) cam.include(p);
  cam.fit(kPanelW, kPanelH);

  // Panel data: the observed panel, then each track after the observed frames.
  std::vector<const Pose*> obs;
  for (const Pose& p : a.observed) obs.push_back(&p);
  const int64_t n_obs = static_cast<int64_t>(a.observed.size());
  std::string panels = "[{\"color\":\"" + o.observed_color + "\",\"ownFrom\":" + std::to_string(frames) + ",\"xy\":" + frames_json(obs, cam) + "}";
  for (const auto& t : a.tracks) {
    std::vector<const Pose*> seq = obs;
    for (const Pose& p : t.frames) seq.push_back(&p);
    panels += ",{\"color\":\"" + t.color + "\",\"ownFrom\":" + std::to_string(n_obs) + ",\"xy\":" + frames_json(seq, cam) + "}";
  }
  panels += "]";
  std::string bones = "[";
  for (const Bone& b : drawn_bones(skeleton))
  {
    if (bones.size() > 1) bones += ',';
    bones += '[';
    bones += std::to_string(b.parent) + "," + std::to_string(b.child) + (b.left ? ",1]" : ",0]");
  }
  bones += "]";
  const int64_t zero = a.zero_frame >= 0 ? a.zero_frame : n_obs - 1;
  const std::string data = "{\"fps\":" + px(a.fps) + ",\"zero\":" + std::to_string(zero) + ",\"frames\":" + std::to_string(frames) +
                           ",\"observedColor\":\"" + o.observed_color + "\",\"leftOpacity\":\"" + kLeftOpacity + "\",\"bones\":" + bones +
                           ",\"panels\":" + panels + "}";

  std::string page = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" + xml_escape(a.title) +
                     "</title>\n<style>\n" + kStyle + "</style>\n<script>\n" + kErrorHook + "</script>\n</head>\n<body>\n";
  page += "<h1>" + xml_escape(a.title) + "</h1>\n<div class=\"panels\">\n";
  std::vector<std::string> labels = {a.observed_label};
  for (const auto& t : a.tracks) labels.push_back(t.label);
  for (size_t i = 0; i < labels.size(); ++i)
    page += "<figure><figcaption>" + xml_escape(labels[i]) + "</figcaption><svg id=\"panel" + std::to_string(i) + "\" width=\"" + px(kPanelW) +
            "\" height=\"" + px(kPanelH) + "\" viewBox=\"0 0 " + px(kPanelW) + " " + px(kPanelH) + "\"><g stroke-width=\"" +
            px(o.stroke_width) + "\" stroke-linecap=\"round\"></g></svg></figure>\n";
  page += "</div>\n<div class=\"controls\"><button id=\"play\" type=\"button\">play</button><input id=\"slider\" type=\"range\" min=\"0\" max=\"" +
          std::to_string(frames - 1) + "\" value=\"0\" aria-label=\"frame\"><span id=\"time\"></span><span>" + rate_text(a.fps) +
          " frames per second</span></div>\n<div class=\"legend\">\n";
  std::vector<LegendEntry> legend = {{o.observed_color, a.observed_label}};
  for (const auto& t : a.tracks) legend.push_back({t.color, t.label});
  legend.push_back({"#333333", "darker: right side, lighter: left side", true});
  for (const auto& e : legend) page += "<span>" + swatch(e.color, e.shading) + xml_escape(e.text) + "</span>\n";
  page += "</div>\n<script type=\"application/json\" id=\"animation-data\">" + data + "</script>\n<script>" + kPlayer +
          "</script>\n</body></html>\n";
  return page;
}

}  // namespace rc::viz
