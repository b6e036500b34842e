// SVG skeleton figures (see skeleton_figure.hpp). Left-side bones are drawn lighter so the two
// sides can be told apart; the legend says so.
#include "viz/skeleton_figure.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace rc::viz {

namespace {

constexpr double kMargin = 12, kTitleFont = 17, kColumnFont = 12, kRowFont = 13, kLegendFont = 12;
constexpr double kSwatch = 24, kSwatchGap = 6, kLegendGap = 22, kLineGap = 6;

// A text box whose top is at y: font size plus room for descenders.
Box text_box(double x, double y, double w, double font, std::string what) { return {x, y, w, 1.3 * font, std::move(what)}; }

}  // namespace

bool overlap(const Box& a, const Box& b) {
  return a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
}

double FigureLayout::text_baseline(const Box& b) const { return b.y + b.h / 1.3; }

size_t figure_rows(const std::vector<FigureColumn>& columns) {
  for (const auto& c : columns)
    if (!c.observed) return 2;
  return 1;
}

std::vector<LegendEntry> figure_legend(const std::vector<FigureColumn>& columns, const FigureOptions& o) {
  std::vector<LegendEntry> legend;
  bool observed = false;
  for (const auto& c : columns) observed = observed || c.observed;
  if (observed) legend.push_back({o.observed_color, o.observed_label});
  if (figure_rows(columns) == 2) {
    legend.push_back({o.truth_color, o.truth_label});
    legend.push_back({o.prediction_color, o.prediction_label});
  }
  legend.push_back({"#333333", "darker: right side, lighter: left side", true});
  return legend;
}

FigureLayout layout_figure(const std::vector<FigureColumn>& columns, const FigureOptions& o) {
  FigureLayout L;
  const size_t rows = figure_rows(columns);
  const std::string row_names[2] = {o.truth_label, o.prediction_label};
  L.legend_entries = figure_legend(columns, o);
  const std::vector<LegendEntry>& legend = L.legend_entries;
  std::vector<double> legend_w;
  double width = 2 * kMargin + static_cast<double>(columns.size()) * o.cell_width;
  width = std::max(width, 2 * kMargin + text_width(o.title, kTitleFont, true));
  for (size_t r = 0; r < rows; ++r) width = std::max(width, 2 * kMargin + text_width(row_names[r], kRowFont));
  for (const auto& e : legend) {
    legend_w.push_back(kSwatch + kSwatchGap + text_width(e.text, kLegendFont));
    width = std::max(width, 2 * kMargin + legend_w.back());
  }
  L.width = width;
  L.title = text_box(kMargin, 8, text_width(o.title, kTitleFont, true), kTitleFont, "title");
  double y = L.title.y + L.title.h + kLineGap;
  for (size_t c = 0; c < columns.size(); ++c) {
    const double cx = kMargin + (static_cast<double>(c) + 0.5) * o.cell_width;
    const double w = std::min(text_width(columns[c].label, kColumnFont), o.cell_width - 4);
    L.column_labels.push_back(text_box(cx - w / 2, y, w, kColumnFont, "column label " + std::to_string(c)));
  }
  y += 1.3 * kColumnFont + kLineGap;
  L.cells.resize(rows);
  for (size_t r = 0; r < rows; ++r) {
    L.row_labels.push_back(text_box(kMargin, y, text_width(row_names[r], kRowFont), kRowFont, "row label " + std::to_string(r)));
    y += 1.3 * kRowFont + 2;
    for (size_t c = 0; c < columns.size(); ++c)
      L.cells[r].push_back({kMargin + static_cast<double>(c) * o.cell_width, y, o.cell_width, o.cell_height,
                            "cell " + std::to_string(r) + " " + std::to_string(c)});
    y += o.cell_height + kLineGap;
  }
  // The legend flows left to right and wraps before an entry that would pass the right margin.
  double x = kMargin;
  y += kLineGap;
  for (size_t i = 0; i < legend.size(); ++i) {
    if (x > kMargin && x + legend_w[i] > width - kMargin) {
      x = kMargin;
      y += 1.3 * kLegendFont + kLineGap;
    }
    L.legend.push_back(text_box(x, y, legend_w[i], kLegendFont, "legend " + std::to_string(i)));
    x += legend_w[i] + kLegendGap;
  }
  L.height = y + 1.3 * kLegendFont + kMargin;
  return L;
}

std::string render_sequences(const motion::Skeleton& skeleton, const std::vector<FigureColumn>& columns,
                             const FigureOptions& o) {
  if (columns.empty()) fail("render: no columns to draw");
  for (size_t c = 0; c < columns.size(); ++c) {
    check_pose(skeleton, columns[c].ground_truth, "column " + std::to_string(c) + " ground truth");
    if (!columns[c].observed) check_pose(skeleton, columns[c].prediction, "column " + std::to_string(c) + " prediction");
  }
  PoseProjection cam(o.azimuth_deg, o.elevation_deg);
  for (const auto& col : columns) {
    cam.include(col.ground_truth);
    if (!col.observed) cam.include(col.prediction);
  }
  cam.fit(o.cell_width, o.cell_height);
  const FigureLayout L = layout_figure(columns, o);
  const std::vector<Bone> bones = drawn_bones(skeleton);

  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + px(L.width) + "\" height=\"" + px(L.height) +
                    "\" viewBox=\"0 0 " + px(L.width) + " " + px(L.height) + "\" font-family=\"sans-serif\">\n";
  svg += "<title>" + xml_escape(o.title) + "</title>\n";
  svg += "<rect x=\"0\" y=\"0\" width=\"" + px(L.width) + "\" height=\"" + px(L.height) + "\" fill=\"white\"/>\n";
  svg += "<text class=\"title\" x=\"" + px(L.title.x) + "\" y=\"" + px(L.text_baseline(L.title)) +
         "\" font-size=\"17\" font-weight=\"bold\">" + xml_escape(o.title) + "</text>\n";
  const std::string row_names[2] = {o.truth_label, o.prediction_label};
  for (size_t r = 0; r < L.row_labels.size(); ++r)
    svg += "<text class=\"row-label\" x=\"" + px(L.row_labels[r].x) + "\" y=\"" + px(L.text_baseline(L.row_labels[r])) +
           "\" font-size=\"13\">" + xml_escape(row_names[r]) + "</text>\n";

  for (size_t c = 0; c < columns.size(); ++c) {
    const Box& label = L.column_labels[c];
    svg += "<text class=\"column-label\" x=\"" + px(label.x + label.w / 2) + "\" y=\"" + px(L.text_baseline(label)) +
           "\" font-size=\"12\" text-anchor=\"middle\">" + xml_escape(columns[c].label) + "</text>\n";
    if (c > 0 && columns[c - 1].observed && !columns[c].observed) {  // on the edge between two cells
      const double x = L.cells[0][c].x;
      svg += "<line class=\"separator\" x1=\"" + px(x) + "\" y1=\"" + px(L.cells[0][c].y) + "\" x2=\"" + px(x) + "\" y2=\"" +
             px(L.cells.back()[c].y + L.cells.back()[c].h) + "\" stroke=\"#999999\" stroke-dasharray=\"4 4\"/>\n";
    }
    for (size_t r = 0; r < L.cells.size(); ++r) {
      const bool observed = columns[c].observed;
      const Pose& pose = (r == 1 && !observed) ? columns[c].prediction : columns[c].ground_truth;
      const std::string& color = observed ? o.observed_color : (r == 0 ? o.truth_color : o.prediction_color);
      const Box& cell = L.cells[r][c];
      const double cx = cell.x + cell.w / 2, cy = cell.y + cell.h / 2;
      svg += "<g class=\"skeleton\" data-row=\"" + std::string(r == 0 ? "truth" : "prediction") + "\" data-column=\"" +
             std::to_string(c) + "\" data-phase=\"" + (observed ? "observed" : "future") + "\" stroke=\"" + color +
             "\" stroke-width=\"" + px(o.stroke_width) + "\" stroke-linecap=\"round\">\n";
      for (const Bone& b : bones) {
        const auto [x0, y0] = cam.to_cell(pose[static_cast<size_t>(b.parent)], cx, cy);
        const auto [x1, y1] = cam.to_cell(pose[static_cast<size_t>(b.child)], cx, cy);
        svg += "<line x1=\"" + px(x0) + "\" y1=\"" + px(y0) + "\" x2=\"" + px(x1) + "\" y2=\"" + px(y1) + "\"" +
               (b.left ? std::string(" stroke-opacity=\"") + kLeftOpacity + "\"" : "") + "/>\n";
      }
      svg += "</g>\n";
    }
  }
  const std::vector<LegendEntry>& legend = L.legend_entries;
  for (size_t i = 0; i < legend.size(); ++i) {
    const Box& b = L.legend[i];
    const std::string sy = px(b.y + b.h / 2);
    const std::string line = "<line class=\"legend\" y1=\"" + sy + "\" y2=\"" + sy + "\" stroke=\"" + legend[i].color + "\" stroke-width=\"3\"";
    if (legend[i].shading) {
      svg += line + " x1=\"" + px(b.x) + "\" x2=\"" + px(b.x + kSwatch / 2) + "\"/>\n";
      svg += line + " x1=\"" + px(b.x + kSwatch / 2) + "\" x2=\"" + px(b.x + kSwatch) + "\" stroke-opacity=\"" + kLeftOpacity + "\"/>\n";
    } else {
      svg += line + " x1=\"" + px(b.x) + "\" x2=\"" + px(b.x + kSwatch) + "\"/>\n";
    }
    svg += "<text class=\"legend\" x=\"" + px(b.x + kSwatch + kSwatchGap) + "\" y=\"" + px(L.text_baseline(b)) +
           "\" font-size=\"12\">" + xml_escape(legend[i].text) + "</text>\n";
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace rc::viz
