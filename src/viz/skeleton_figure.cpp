// SVG skeleton figures (see skeleton_figure.hpp). Camera: turn by the azimuth about y (the
// skeletons' up axis), tilt by the elevation about x, drop depth (orthographic). Left-side bones
// (names starting "Left" or "L" + capital, e.g. LHipJoint) are drawn lighter, so the two sides can
// be told apart.
#include "viz/skeleton_figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.hpp"

namespace rc::viz {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string esc(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

bool is_left(const std::string& name) {
  if (name.rfind("Left", 0) == 0) return true;
  return name.size() > 1 && name[0] == 'L' && name[1] >= 'A' && name[1] <= 'Z';
}

struct Camera {
  double ca, sa, ce, se;
  std::pair<double, double> project(const motion::Vec3& p) const {
    const double x = ca * p[0] + sa * p[2];
    const double z = -sa * p[0] + ca * p[2];
    const double y = ce * p[1] - se * z;
    return {x, y};
  }
};

void check_pose(const motion::Skeleton& s, const Pose& pose, size_t column, const char* what) {
  if (static_cast<int>(pose.size()) != s.num_joints())
    fail("render: column " + std::to_string(column) + " " + what + " has " + std::to_string(pose.size()) +
         " joints, the skeleton " + std::to_string(s.num_joints()));
  for (const auto& p : pose)
    for (double v : p)
      if (!std::isfinite(v)) fail("render: column " + std::to_string(column) + " " + what + " has a non-finite coordinate");
}

}  // namespace

std::string render_sequences(const motion::Skeleton& skeleton, const std::vector<FigureColumn>& columns,
                             const FigureOptions& o) {
  if (columns.empty()) fail("render: no columns to draw");
  for (size_t c = 0; c < columns.size(); ++c) {
    check_pose(skeleton, columns[c].ground_truth, c, "ground truth");
    if (!columns[c].observed) check_pose(skeleton, columns[c].prediction, c, "prediction");
  }
  const Camera cam{std::cos(o.azimuth_deg * kPi / 180), std::sin(o.azimuth_deg * kPi / 180),
                   std::cos(o.elevation_deg * kPi / 180), std::sin(o.elevation_deg * kPi / 180)};

  // One scale for the whole figure: the bounding box of every projected pose.
  double umin = std::numeric_limits<double>::max(), umax = -umin, vmin = umin, vmax = -umin;
  auto grow = [&](const Pose& pose) {
    for (const auto& p : pose) {
      const auto [u, v] = cam.project(p);
      umin = std::min(umin, u);
      umax = std::max(umax, u);
      vmin = std::min(vmin, v);
      vmax = std::max(vmax, v);
    }
  };
  for (const auto& col : columns) {
    grow(col.ground_truth);
    if (!col.observed) grow(col.prediction);
  }
  const double du = std::max(umax - umin, 1e-9), dv = std::max(vmax - vmin, 1e-9);
  const double scale = std::min(0.85 * o.cell_width / du, 0.85 * o.cell_height / dv);
  const double uc = 0.5 * (umin + umax), vc = 0.5 * (vmin + vmax);

  const double left = 120.0, top = 62.0;
  const double width = left + static_cast<double>(columns.size()) * o.cell_width + 16.0;
  const double height = top + 2.0 * o.cell_height + 44.0;

  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(width) + "\" height=\"" + num(height) +
                    "\" viewBox=\"0 0 " + num(width) + " " + num(height) + "\" font-family=\"sans-serif\">\n";
  svg += "<title>" + esc(o.title) + "</title>\n";
  svg += "<rect x=\"0\" y=\"0\" width=\"" + num(width) + "\" height=\"" + num(height) + "\" fill=\"white\"/>\n";
  svg += "<text class=\"title\" x=\"12\" y=\"26\" font-size=\"17\" font-weight=\"bold\">" + esc(o.title) + "</text>\n";
  const std::string row_names[2] = {o.truth_label, o.prediction_label};
  for (int r = 0; r < 2; ++r)
    svg += "<text class=\"row-label\" x=\"12\" y=\"" + num(top + (r + 0.5) * o.cell_height) + "\" font-size=\"14\">" +
           esc(row_names[r]) + "</text>\n";

  for (size_t c = 0; c < columns.size(); ++c) {
    const double cx = left + (static_cast<double>(c) + 0.5) * o.cell_width;
    svg += "<text class=\"column-label\" x=\"" + num(cx) + "\" y=\"" + num(top - 8) +
           "\" font-size=\"12\" text-anchor=\"middle\">" + esc(columns[c].label) + "</text>\n";
    if (c > 0 && columns[c - 1].observed && !columns[c].observed) {
      const double x = left + static_cast<double>(c) * o.cell_width;
      svg += "<line class=\"separator\" x1=\"" + num(x) + "\" y1=\"" + num(top - 22) + "\" x2=\"" + num(x) + "\" y2=\"" +
             num(top + 2 * o.cell_height) + "\" stroke=\"#999999\" stroke-dasharray=\"4 4\"/>\n";
    }
    for (int r = 0; r < 2; ++r) {
      const bool observed = columns[c].observed;
      const Pose& pose = (r == 1 && !observed) ? columns[c].prediction : columns[c].ground_truth;
      const std::string& color = observed ? o.observed_color : (r == 0 ? o.truth_color : o.prediction_color);
      const double cy = top + (r + 0.5) * o.cell_height;
      svg += "<g class=\"skeleton\" data-row=\"" + std::string(r == 0 ? "truth" : "prediction") + "\" data-column=\"" +
             std::to_string(c) + "\" data-phase=\"" + (observed ? "observed" : "future") + "\" stroke=\"" + color +
             "\" stroke-width=\"" + num(o.stroke_width) + "\" stroke-linecap=\"round\">\n";
      for (int j = 0; j < skeleton.num_joints(); ++j) {
        const int p = skeleton.parents[static_cast<size_t>(j)];
        if (p < 0) continue;
        const motion::Vec3& a = pose[static_cast<size_t>(p)];
        const motion::Vec3& b = pose[static_cast<size_t>(j)];
        if (std::hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2]) < 1e-9) continue;  // zero-length bone (twin joints)
        const auto [u0, v0] = cam.project(a);
        const auto [u1, v1] = cam.project(b);
        svg += "<line x1=\"" + num(cx + scale * (u0 - uc)) + "\" y1=\"" + num(cy - scale * (v0 - vc)) + "\" x2=\"" +
               num(cx + scale * (u1 - uc)) + "\" y2=\"" + num(cy - scale * (v1 - vc)) + "\"" +
               (is_left(skeleton.names[static_cast<size_t>(j)]) ? " stroke-opacity=\"0.55\"" : "") + "/>\n";
      }
      svg += "</g>\n";
    }
  }
  // Legend.
  const double ly = top + 2 * o.cell_height + 26;
  const std::pair<std::string, std::string> legend[3] = {
      {o.observed_color, "observed"}, {o.truth_color, o.truth_label}, {o.prediction_color, o.prediction_label}};
  for (int i = 0; i < 3; ++i) {
    const double x = left + i * 150.0;
    svg += "<line class=\"legend\" x1=\"" + num(x) + "\" y1=\"" + num(ly - 4) + "\" x2=\"" + num(x + 24) + "\" y2=\"" +
           num(ly - 4) + "\" stroke=\"" + legend[i].first + "\" stroke-width=\"3\"/>\n";
    svg += "<text class=\"legend\" x=\"" + num(x + 30) + "\" y=\"" + num(ly) + "\" font-size=\"12\">" + esc(legend[i].second) +
           "</text>\n";
  }
  svg += "</svg>\n";
  return svg;
}

std::string render_sequences_html(const motion::Skeleton& skeleton, const std::vector<FigureColumn>& columns,
                                  const FigureOptions& options) {
  return "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + esc(options.title) +
         "</title></head>\n<body style=\"margin:0;background:white\">\n" + render_sequences(skeleton, columns, options) +
         "</body></html>\n";
}

}  // namespace rc::viz
