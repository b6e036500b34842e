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
  const std::string html = render_sequences_html(sk, cols, o);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(xml_problem(html.substr(html.find("<svg"), html.find("</svg>") + 6 - html.find("<svg"))), "");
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
