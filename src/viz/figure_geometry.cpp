// Shared figure geometry (see figure_geometry.hpp).
#include "viz/figure_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "core/error.hpp"

namespace rc::viz {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

PoseProjection::PoseProjection(double azimuth_deg, double elevation_deg)
    : ca_(std::cos(azimuth_deg * kPi / 180)),
      sa_(std::sin(azimuth_deg * kPi / 180)),
      ce_(std::cos(elevation_deg * kPi / 180)),
      se_(std::sin(elevation_deg * kPi / 180)),
      umin_(std::numeric_limits<double>::max()),
      umax_(-umin_),
      vmin_(umin_),
      vmax_(-umin_) {}

std::pair<double, double> PoseProjection::project(const motion::Vec3& p) const {
  const double x = ca_ * p[0] + sa_ * p[2];
  const double z = -sa_ * p[0] + ca_ * p[2];
  return {x, ce_ * p[1] - se_ * z};
}

void PoseProjection::include(const Pose& pose) {
  for (const auto& p : pose) {
    const auto [u, v] = project(p);
    umin_ = std::min(umin_, u);
    umax_ = std::max(umax_, u);
    vmin_ = std::min(vmin_, v);
    vmax_ = std::max(vmax_, v);
  }
}

void PoseProjection::fit(double cell_w, double cell_h, double fill) {
  if (umin_ > umax_) umin_ = umax_ = vmin_ = vmax_ = 0;  // nothing included
  const double du = std::max(umax_ - umin_, 1e-9), dv = std::max(vmax_ - vmin_, 1e-9);
  scale_ = std::min(fill * cell_w / du, fill * cell_h / dv);
  uc_ = 0.5 * (umin_ + umax_);
  vc_ = 0.5 * (vmin_ + vmax_);
}

std::pair<double, double> PoseProjection::to_cell(const motion::Vec3& p, double cx, double cy) const {
  const auto [u, v] = project(p);
  return {cx + scale_ * (u - uc_), cy - scale_ * (v - vc_)};
}

std::vector<Bone> drawn_bones(const motion::Skeleton& s) {
  std::vector<Bone> bones;
  for (int j = 0; j < s.num_joints(); ++j) {
    const int p = s.parents[static_cast<size_t>(j)];
    const motion::Vec3& o = s.offsets[static_cast<size_t>(j)];
    if (p < 0 || std::hypot(o[0], o[1], o[2]) < 1e-9) continue;
    const std::string& name = s.names[static_cast<size_t>(j)];
    const bool left = name.rfind("Left", 0) == 0 || (name.size() > 1 && name[0] == 'L' && name[1] >= 'A' && name[1] <= 'Z');
    bones.push_back({p, j, left});
  }
  return bones;
}

void check_pose(const motion::Skeleton& s, const Pose& pose, const std::string& where) {
  if (static_cast<int>(pose.size()) != s.num_joints())
    fail("render: " + where + " has " + std::to_string(pose.size()) + " joints, the skeleton " + std::to_string(s.num_joints()));
  for (const auto& p : pose)
    for (double v : p)
      if (!std::isfinite(v)) fail("render: " + where + " has a non-finite coordinate");
}

std::string xml_escape(const std::string& s) {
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

std::string px(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

std::string rate_text(double fps) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", fps);
  return buf;
}

double text_width(const std::string& text, double font_size, bool bold) {
  double em = 0;
  for (unsigned char c : text) {
    if (c >= 0x80 && c < 0xC0) continue;  // UTF-8 continuation byte: counted with its lead byte
    if (std::strchr("il.,:;'|!()[] jft", c)) em += 0.36;
    else if (std::strchr("mwMW@", c)) em += 0.92;
    else if (c >= 'A' && c <= 'Z') em += 0.74;
    else em += 0.64;  // digits, the other lower-case letters, '-', '/', '<', ...
  }
  return std::ceil(em * font_size * (bold ? 1.1 : 1.0));
}

}  // namespace rc::viz
