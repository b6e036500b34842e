// SVG loss curve (see loss_plot.hpp). Log10 y axis with decade ticks; x axis = optimiser step.
#include "train/loss_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/checkpoint_file.hpp"

namespace rc::train {

namespace {

constexpr double kW = 720, kH = 420, kLeft = 80, kRight = 20, kTop = 40, kBottom = 55;

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else o += c;
  }
  return o;
}

struct Series {
  std::vector<double> x, y;  // y already log10
};

}  // namespace

std::string loss_curve_svg(const std::vector<LogRow>& rows, const std::string& title) {
  Series train, val, smooth;
  for (const auto& r : rows) {
    if (!(r.nll_1_per_sample > 0) || !std::isfinite(r.nll_1_per_sample)) continue;
    Series& s = r.kind == "val" ? val : train;
    s.x.push_back(static_cast<double>(r.step));
    s.y.push_back(std::log10(r.nll_1_per_sample));
  }
  // Moving average over a window of ~2% of the steps (at least 1), in log space.
  const size_t win = std::max<size_t>(1, train.y.size() / 50);
  double acc = 0;
  for (size_t i = 0; i < train.y.size(); ++i) {
    acc += train.y[i];
    if (i >= win) acc -= train.y[i - win];
    if (i + 1 >= win) {
      smooth.x.push_back(train.x[i]);
      smooth.y.push_back(acc / static_cast<double>(win));
    }
  }
  double xmin = 0, xmax = 1, ymin = 0, ymax = 1;
  bool any = false;
  for (const Series* s : {&train, &val})
    for (size_t i = 0; i < s->x.size(); ++i) {
      if (!any) { xmin = xmax = s->x[i]; ymin = ymax = s->y[i]; any = true; }
      xmin = std::min(xmin, s->x[i]); xmax = std::max(xmax, s->x[i]);
      ymin = std::min(ymin, s->y[i]); ymax = std::max(ymax, s->y[i]);
    }
  xmin = std::min(xmin, 0.0);
  if (xmax <= xmin) xmax = xmin + 1;
  ymin = std::floor(ymin);
  ymax = std::ceil(ymax);
  if (ymax <= ymin) ymax = ymin + 1;
  const double pw = kW - kLeft - kRight, ph = kH - kTop - kBottom;
  auto px = [&](double x) { return kLeft + (x - xmin) / (xmax - xmin) * pw; };
  auto py = [&](double y) { return kTop + (ymax - y) / (ymax - ymin) * ph; };

  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kW << "\" height=\"" << kH << "\" viewBox=\"0 0 " << kW << " " << kH
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  // A long title (the run's configuration) is split at the ", " nearest its middle so it fits.
  std::vector<std::string> title_lines{title};
  if (title.size() > 80) {
    const size_t mid = title.size() / 2;
    auto off_mid = [mid](size_t at) { return at > mid ? at - mid : mid - at; };
    size_t best = std::string::npos;
    for (size_t at = title.find(", "); at != std::string::npos; at = title.find(", ", at + 1))
      if (best == std::string::npos || off_mid(at) < off_mid(best)) best = at;
    if (best != std::string::npos) title_lines = {title.substr(0, best + 1), title.substr(best + 2)};
  }
  for (size_t i = 0; i < title_lines.size(); ++i)
    o << "<text x=\"" << kW / 2 << "\" y=\"" << (title_lines.size() == 1 ? 22 : 16 + 15 * static_cast<int>(i))
      << "\" text-anchor=\"middle\" font-size=\"" << (title_lines.size() == 1 ? 14 : 12) << "\">" << escape(title_lines[i])
      << "</text>\n";
  // Axes and ticks.
  o << "<rect x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  for (double d = ymin; d <= ymax + 1e-9; d += 1) {
    o << "<line x1=\"" << kLeft << "\" x2=\"" << kLeft + pw << "\" y1=\"" << fmt(py(d)) << "\" y2=\"" << fmt(py(d))
      << "\" stroke=\"#ddd\"/>\n";
    o << "<text x=\"" << kLeft - 6 << "\" y=\"" << fmt(py(d) + 4) << "\" text-anchor=\"end\">1e" << static_cast<int>(d) << "</text>\n";
  }
  const double span = xmax - xmin;
  const double raw = span / 6;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / mag < 2 ? 2 * mag : raw / mag < 5 ? 5 * mag : 10 * mag;
  for (double x = std::ceil(xmin / step) * step; x <= xmax + 1e-9; x += step) {
    o << "<line x1=\"" << fmt(px(x)) << "\" x2=\"" << fmt(px(x)) << "\" y1=\"" << kTop + ph << "\" y2=\"" << kTop + ph + 5
      << "\" stroke=\"black\"/>\n";
    o << "<text x=\"" << fmt(px(x)) << "\" y=\"" << kTop + ph + 18 << "\" text-anchor=\"middle\">" << static_cast<long long>(x)
      << "</text>\n";
  }
  o << "<text x=\"" << kLeft + pw / 2 << "\" y=\"" << kH - 12 << "\" text-anchor=\"middle\">optimiser step</text>\n";
  o << "<text transform=\"translate(18," << kTop + ph / 2 << ") rotate(-90)\" text-anchor=\"middle\">nll_1 per sample (log scale)</text>\n";
  auto polyline = [&](const Series& s, const char* color, double width, double opacity) {
    if (s.x.empty()) return;
    o << "<polyline fill=\"none\" stroke=\"" << color << "\" stroke-width=\"" << width << "\" stroke-opacity=\"" << opacity
      << "\" points=\"";
    for (size_t i = 0; i < s.x.size(); ++i) o << fmt(px(s.x[i])) << "," << fmt(py(s.y[i])) << " ";
    o << "\"/>\n";
  };
  polyline(train, "#7fa7d9", 1, 0.6);
  polyline(smooth, "#1f4e99", 2, 1);
  polyline(val, "#d9541e", 2, 1);
  for (size_t i = 0; i < val.x.size(); ++i)
    o << "<circle cx=\"" << fmt(px(val.x[i])) << "\" cy=\"" << fmt(py(val.y[i])) << "\" r=\"3\" fill=\"#d9541e\"/>\n";
  // Legend.
  const double lx = kLeft + pw - 200, ly = kTop + 12;
  o << "<rect x=\"" << lx - 8 << "\" y=\"" << ly - 12 << "\" width=\"200\" height=\"56\" fill=\"white\" stroke=\"#999\"/>\n"
    << "<line x1=\"" << lx << "\" x2=\"" << lx + 24 << "\" y1=\"" << ly << "\" y2=\"" << ly << "\" stroke=\"#7fa7d9\"/>"
    << "<text x=\"" << lx + 30 << "\" y=\"" << ly + 4 << "\">train (per step)</text>\n"
    << "<line x1=\"" << lx << "\" x2=\"" << lx + 24 << "\" y1=\"" << ly + 16 << "\" y2=\"" << ly + 16
    << "\" stroke=\"#1f4e99\" stroke-width=\"2\"/>"
    << "<text x=\"" << lx + 30 << "\" y=\"" << ly + 20 << "\">train (moving average)</text>\n"
    << "<line x1=\"" << lx << "\" x2=\"" << lx + 24 << "\" y1=\"" << ly + 32 << "\" y2=\"" << ly + 32
    << "\" stroke=\"#d9541e\" stroke-width=\"2\"/>"
    << "<text x=\"" << lx + 30 << "\" y=\"" << ly + 36 << "\">validation (eval mode)</text>\n";
  if (!any) o << "<text x=\"" << kW / 2 << "\" y=\"" << kH / 2 << "\" text-anchor=\"middle\">no data yet</text>\n";
  o << "</svg>\n";
  return o.str();
}

void write_loss_curve_svg(const std::string& path, const std::vector<LogRow>& rows, const std::string& title) {
  io::write_file_atomic(path, loss_curve_svg(rows, title));
}

}  // namespace rc::train
