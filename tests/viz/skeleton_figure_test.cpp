// Tests for src/viz/skeleton_figure.cpp and src/viz/srnn8_figure.cpp: the SVG is well-formed XML
// (checked by a small independent tag/attribute parser), has two skeleton groups per column with
// one line per non-zero-length bone, carries the title / row / column labels (escaped), and bad
// input is an rc::Error. Real data: the srnn8 figure's columns and labels.
#include "viz/skeleton_figure.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "eval/zero_velocity.hpp"
#include "motion/fk.hpp"
#include "motion/temp_dir.hpp"
#include "support/paths.hpp"
#include "viz/srnn8_figure.hpp"

namespace rc::viz {
namespace {

using rc::testing::fails_with;

// Checks XML well-formedness: balanced, properly nested tags, quoted attributes, no raw '<' or
// stray '&' in text. Returns "" when fine, else what is wrong.
std::string xml_problem(const std::string& doc) {
  std::vector<std::string> stack;
  size_t i = 0;
  while (i < doc.size()) {
    if (doc[i] == '&') {
      const size_t semi = doc.find(';', i);
      if (semi == std::string::npos || semi - i > 6) return "stray & at " + std::to_string(i);
      i = semi + 1;
      continue;
    }
    if (doc[i] != '<') {
      ++i;
      continue;
    }
    if (doc.compare(i, 2, "<?") == 0 || doc.compare(i, 2, "<!") == 0) {
      const size_t end = doc.find('>', i);
      if (end == std::string::npos) return "unterminated declaration";
      i = end + 1;
      continue;
    }
    const size_t end = doc.find('>', i);
    if (end == std::string::npos) return "unterminated tag at " + std::to_string(i);
    std::string tag = doc.substr(i + 1, end - i - 1);
    i = end + 1;
    if (!tag.empty() && tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (stack.empty() || stack.back() != name) return "closing </" + name + "> does not match";
      stack.pop_back();
      continue;
    }
    const bool self_closing = !tag.empty() && tag.back() == '/';
    if (self_closing) tag.pop_back();
    const size_t sp = tag.find_first_of(" \n");
    const std::string name = tag.substr(0, sp);
    if (name.empty()) return "empty tag name";
    // Attributes: name="value" pairs.
    size_t p = sp == std::string::npos ? tag.size() : sp;
    while (p < tag.size()) {
      while (p < tag.size() && (tag[p] == ' ' || tag[p] == '\n')) ++p;
      if (p >= tag.size()) break;
      const size_t eq = tag.find('=', p);
      if (eq == std::string::npos || eq + 1 >= tag.size() || tag[eq + 1] != '"') return "unquoted attribute in <" + name + ">";
      const size_t close = tag.find('"', eq + 2);
      if (close == std::string::npos) return "unterminated attribute in <" + name + ">";
      if (tag.substr(eq + 2, close - eq - 2).find('<') != std::string::npos) return "'<' inside an attribute";
      p = close + 1;
    }
    if (!self_closing) stack.push_back(name);
  }
  if (!stack.empty()) return "unclosed <" + stack.back() + ">";
  return "";
}

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(SkeletonFigure, XmlCheckerRejectsBrokenDocuments) {
  EXPECT_EQ(xml_problem("<a><b x=\"1\"/></a>"), "");
  EXPECT_NE(xml_problem("<a><b></a>"), "");
  EXPECT_NE(xml_problem("<a x=1></a>"), "");
  EXPECT_NE(xml_problem("<a>x & y</a>"), "");
}

TEST(SkeletonFigure, StructureAndLabels) {
  const motion::Skeleton& sk = motion::h36m_skeleton();
  std::vector<double> rot(96, 0.0);
  const Pose rest = motion::fk_expmap(sk, rot.data());
  rot[3 * 17] = 0.8;  // raise an arm in the "prediction"
  const Pose moved = motion::fk_expmap(sk, rot.data());
  std::vector<FigureColumn> cols;
  cols.push_back({rest, {}, "-40 ms", true});
  cols.push_back({rest, {}, "0 ms", true});
  cols.push_back({rest, moved, "80 ms", false});
  cols.push_back({rest, moved, "160 ms", false});
  FigureOptions o;
  o.title = "walking <test> & co";
  const std::string svg = render_sequences(sk, cols, o);
  EXPECT_EQ(xml_problem(svg), "") << svg.substr(0, 400);
  EXPECT_EQ(count(svg, "<g class=\"skeleton\""), 8u);
  EXPECT_EQ(count(svg, "data-phase=\"observed\""), 4u);
  EXPECT_EQ(count(svg, "data-row=\"prediction\" data-column=\"3\" data-phase=\"future\" stroke=\"" + o.prediction_color), 1u);
  // H3.6M: 31 bones, 4 of zero length (joints 20, 23, 28, 31 have zero offsets, docs/protocols.md §3b) -> 27 lines.
  EXPECT_EQ(count(svg, "<line x1="), 8u * 27u);
  EXPECT_NE(svg.find("walking &lt;test&gt; &amp; co"), std::string::npos);
  for (const char* label : {">-40 ms<", ">0 ms<", ">80 ms<", ">160 ms<", ">ground truth<", ">prediction<", ">observed<"})
    EXPECT_NE(svg.find(label), std::string::npos) << label;
  EXPECT_EQ(count(svg, "class=\"separator\""), 1u);
  EXPECT_NE(svg.find(">darker: right side, lighter: left side<"), std::string::npos);
}

// Columns of the rest pose (observed first) for layout tests.
std::vector<FigureColumn> rest_columns(size_t observed, size_t future) {
  const motion::Skeleton& sk = motion::cmu_skeleton();
  std::vector<double> rot(117, 0.0);
  const Pose rest = motion::fk_expmap(sk, rot.data());
  std::vector<FigureColumn> cols;
  for (size_t c = 0; c < observed + future; ++c) cols.push_back({rest, c < observed ? Pose{} : rest, "-1000 ms", c < observed});
  return cols;
}

std::string describe(const Box& b) {
  return b.what + " [" + std::to_string(b.x) + ", " + std::to_string(b.y) + ", " + std::to_string(b.w) + " x " + std::to_string(b.h) + "]";
}

// Labels and legend never overlap a drawing cell or each other, and everything lies inside the
// figure, at any skeleton count, with or without future columns, with the longest labels the
// commands use.
TEST(SkeletonFigure, LayoutBoxesNeverOverlap) {
  EXPECT_TRUE(overlap({0, 0, 10, 10, "a"}, {9, 9, 10, 10, "b"}));
  EXPECT_FALSE(overlap({0, 0, 10, 10, "a"}, {10, 0, 10, 10, "b"}));  // touching edges
  size_t layouts = 0;
  for (size_t observed = 0; observed <= 4; ++observed)
    for (size_t future = 0; future <= 13; ++future) {
      if (observed + future == 0) continue;
      for (int labels = 0; labels < 2; ++labels) {
        FigureOptions o;
        o.title = labels ? "cmu_walking_recorded_at_home.bvh: the held-out second after frame 1234, ground truth vs "
                           "a_long_checkpoint_name.ckpt (checkpoint)"
                         : "x";
        if (labels) o.truth_label = "last observed frame (no ground truth after the clip)";
        const std::vector<FigureColumn> cols = rest_columns(observed, future);
        const FigureLayout L = layout_figure(cols, o);
        ++layouts;
        ASSERT_EQ(L.cells.size(), future ? 2u : 1u);
        ASSERT_EQ(L.row_labels.size(), L.cells.size());
        ASSERT_EQ(L.legend.size(), figure_legend(cols, o).size());
        std::vector<Box> text = {L.title};
        text.insert(text.end(), L.column_labels.begin(), L.column_labels.end());
        text.insert(text.end(), L.row_labels.begin(), L.row_labels.end());
        text.insert(text.end(), L.legend.begin(), L.legend.end());
        std::vector<Box> cells;
        for (const auto& row : L.cells) cells.insert(cells.end(), row.begin(), row.end());
        std::vector<Box> all = text;
        all.insert(all.end(), cells.begin(), cells.end());
        for (const Box& b : all) {
          EXPECT_TRUE(b.w > 0 && b.h > 0) << describe(b);
          EXPECT_TRUE(b.x >= 0 && b.y >= 0 && b.x + b.w <= L.width && b.y + b.h <= L.height)
              << describe(b) << " outside " << L.width << " x " << L.height;
        }
        for (size_t i = 0; i < all.size(); ++i)
          for (size_t j = i + 1; j < all.size(); ++j)
            EXPECT_FALSE(overlap(all[i], all[j])) << describe(all[i]) << " overlaps " << describe(all[j]) << " (" << observed
                                                  << " observed, " << future << " future columns)";
      }
    }
  EXPECT_EQ(layouts, 2u * (5u * 14u - 1u));
}

// The drawing follows the layout: every bone of a skeleton group lies inside that group's cell,
// and every text sits on its layout box's baseline.
TEST(SkeletonFigure, SvgGeometryFollowsTheLayout) {
  const motion::Skeleton& sk = motion::cmu_skeleton();
  std::vector<double> rot(117, 0.0);
  rot[3 * 2] = 1.2;  // a leg swung forward, so the poses' extent differs between columns
  std::vector<FigureColumn> cols = rest_columns(2, 3);
  cols[3].prediction = motion::fk_expmap(sk, rot.data());
  FigureOptions o;
  o.title = "geometry";
  o.truth_label = "last observed frame (no ground truth after the clip)";
  const std::string svg = render_sequences(sk, cols, o);
  const FigureLayout L = layout_figure(cols, o);
  auto attr = [](const std::string& tag, const std::string& name) {
    const size_t p = tag.find(" " + name + "=\"");
    EXPECT_NE(p, std::string::npos) << name << " in " << tag;
    return p == std::string::npos ? 0.0 : std::stod(tag.substr(p + name.size() + 3));
  };
  size_t lines = 0;
  for (size_t g = svg.find("<g class=\"skeleton\""); g != std::string::npos; g = svg.find("<g class=\"skeleton\"", g + 1)) {
    const std::string head = svg.substr(g, svg.find('>', g) - g);
    const size_t row = head.find("data-row=\"truth\"") != std::string::npos ? 0 : 1;
    const size_t col = static_cast<size_t>(attr(head, "data-column"));
    const Box& cell = L.cells.at(row).at(col);
    const size_t end = svg.find("</g>", g);
    for (size_t l = svg.find("<line ", g); l < end; l = svg.find("<line ", l + 1)) {
      const std::string tag = svg.substr(l, svg.find("/>", l) - l);
      for (const char* x : {"x1", "x2"}) EXPECT_TRUE(attr(tag, x) >= cell.x && attr(tag, x) <= cell.x + cell.w) << tag << " " << describe(cell);
      for (const char* y : {"y1", "y2"}) EXPECT_TRUE(attr(tag, y) >= cell.y && attr(tag, y) <= cell.y + cell.h) << tag << " " << describe(cell);
      ++lines;
    }
  }
  EXPECT_EQ(lines, 2u * 5u * drawn_bones(sk).size());  // observed columns are drawn in both rows
  const size_t row_label = svg.find("<text class=\"row-label\"");
  ASSERT_NE(row_label, std::string::npos);
  const std::string tag = svg.substr(row_label, svg.find('>', row_label) - row_label);
  EXPECT_DOUBLE_EQ(attr(tag, "x"), std::stod(px(L.row_labels[0].x)));
  EXPECT_DOUBLE_EQ(attr(tag, "y"), std::stod(px(L.text_baseline(L.row_labels[0]))));
  EXPECT_LT(L.text_baseline(L.row_labels[0]), L.cells[0][0].y);  // the label's baseline is above the drawing
}

TEST(SkeletonFigure, BadInputIsAnError) {
  const motion::Skeleton& sk = motion::h36m_skeleton();
  std::vector<double> rot(96, 0.0);
  const Pose rest = motion::fk_expmap(sk, rot.data());
  EXPECT_TRUE(fails_with([&] { render_sequences(sk, {}, {}); }, {"no columns"}));
  EXPECT_TRUE(fails_with([&] { render_sequences(sk, {{rest, {}, "80 ms", false}}, {}); }, {"column 0", "prediction", "0 joints"}));
  Pose bad = rest;
  bad[3][1] = std::nan("");
  EXPECT_TRUE(fails_with([&] { render_sequences(sk, {{bad, {}, "0 ms", true}}, {}); }, {"non-finite"}));
}

TEST(SkeletonFigureRealData, Srnn8FigureColumns) {
  const std::string dir = rc::testing::data_dir() + "/h36m";
  RC_REQUIRE_PATH(dir);
  eval::ZeroVelocity zv;
  Srnn8FigureSpec spec;
  spec.data_dir = dir;
  spec.action = "walking";
  spec.sequence = 1;
  std::string title;
  const auto cols = srnn8_figure_columns(spec, zv, &title);
  ASSERT_EQ(cols.size(), 3u + 6u);  // -320, -160, 0 ms; 160, 320, ..., 960 ms
  EXPECT_EQ(cols[0].label, "-320 ms");
  EXPECT_EQ(cols[3].label, "160 ms");
  EXPECT_EQ(cols.back().label, "960 ms");
  EXPECT_NE(title.find("start frame 955"), std::string::npos) << title;
  // Zero velocity: every predicted pose is the last observed pose.
  for (size_t j = 0; j < 32; ++j)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(cols.back().prediction[j][c], cols[2].ground_truth[j][c], 1e-3);
  spec.every_ms = 200;
  EXPECT_EQ(srnn8_figure_columns(spec, zv).back().label, "1000 ms");
  spec.every_ms = 100;
  EXPECT_TRUE(fails_with([&] { srnn8_figure_columns(spec, zv); }, {"multiple of 40"}));
  spec.every_ms = 160;
  spec.action = "waiting";
  EXPECT_TRUE(fails_with([&] { srnn8_figure_columns(spec, zv); }, {"waiting", "missing S5/waiting_1.txt"}));
  spec.action = "walking";
  const std::string svg = render_srnn8_figure(spec, zv);
  EXPECT_EQ(xml_problem(svg), "");
  EXPECT_EQ(count(svg, "<g class=\"skeleton\""), 18u);
}

}  // namespace
}  // namespace rc::viz
