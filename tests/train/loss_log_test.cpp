// log.csv: rows round-trip, resume drops rows after the checkpoint step, a truncated last line
// (killed process) is tolerated, a malformed middle line is an error naming file:line.
// loss.svg: the curve holds one point per logged value.
#include "train/loss_log.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "train/early_stopping.hpp"
#include "train/loss_plot.hpp"

namespace rc::train {
namespace {

std::string tmp_path(const char* name) {
  const auto dir = std::filesystem::temp_directory_path() / "rc_loss_log_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

LogRow row(const char* kind, int64_t step, double nll) {
  LogRow r;
  r.kind = kind;
  r.epoch = step / 10;
  r.step = step;
  r.samples = 8;
  r.elapsed_s = 0.5 * static_cast<double>(step);
  r.kl = 0.125;
  r.nll_1 = nll * 8;
  r.nll_2 = 3;
  r.loss = r.kl + r.nll_1 + r.nll_2;
  r.nll_1_per_sample = nll;
  return r;
}

TEST(LossLog, RoundTripAndResume) {
  const std::string path = tmp_path("log.csv");
  {
    LossLog log(path);
    for (int s = 1; s <= 5; ++s) log.append(row("train", s, 1000.0 / s));
    log.append(row("val", 5, 250.0));
  }
  auto rows = read_log(path);
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[5].kind, "val");
  EXPECT_DOUBLE_EQ(rows[2].nll_1_per_sample, 1000.0 / 3);
  EXPECT_DOUBLE_EQ(rows[2].loss, 0.125 + 8000.0 / 3 + 3);
  {
    LossLog log(path, 3);  // resume from a checkpoint at step 3
    EXPECT_EQ(log.rows().size(), 3u);
    log.append(row("train", 4, 1.0));
  }
  rows = read_log(path);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[3].step, 4);
  EXPECT_DOUBLE_EQ(rows[3].nll_1_per_sample, 1.0);
}

TEST(LossLog, TruncatedLastLineIgnoredMalformedLineRefused) {
  const std::string path = tmp_path("cut.csv");
  {
    std::ofstream o(path);
    o << log_header() << "\n" << format_log_row(row("train", 1, 2.0)) << "\ntrain,0,2,8,1.0,0.1";
  }
  EXPECT_EQ(read_log(path).size(), 1u);
  {
    std::ofstream o(path);
    o << log_header() << "\ntrain,0,1,8,x,0,0,0,0,0\n" << format_log_row(row("train", 2, 2.0)) << "\n";
  }
  try {
    read_log(path);
    FAIL();
  } catch (const rc::Error& e) {
    EXPECT_NE(std::string(e.what()).find("cut.csv:2: malformed log row"), std::string::npos) << e.what();
  }
}

TEST(LossPlot, OnePointPerValueAndValidationMarkers) {
  std::vector<LogRow> rows;
  for (int s = 1; s <= 100; ++s) rows.push_back(row("train", s, 1e5 / s));
  for (int e = 1; e <= 4; ++e) rows.push_back(row("val", 25 * e, 1e4 / e));
  const std::string svg = loss_curve_svg(rows, "test <run>");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("test &lt;run&gt;"), std::string::npos);
  size_t circles = 0;
  for (size_t p = svg.find("<circle"); p != std::string::npos; p = svg.find("<circle", p + 1)) ++circles;
  EXPECT_EQ(circles, 4u);
  // Decade ticks from 1e1 (min 1e5/100 = 1e3 -> floor 3; val min 2500 -> 3) up to 1e5.
  EXPECT_NE(svg.find(">1e3<"), std::string::npos);
  EXPECT_NE(svg.find(">1e5<"), std::string::npos);
  EXPECT_EQ(svg.find(">1e2<"), std::string::npos);
  EXPECT_NE(loss_curve_svg({}, "empty").find("no data yet"), std::string::npos);
}

TEST(LossPlot, LongTitleIsSplitAtTheCommaNearestItsMiddle) {
  const std::string first = "training cmu (paper protocol), joints 24, T 25 to 25, width 256,";
  const std::string second = "encoder 256/256, chunks 5 4 4 4 4 4, groups 2, residual frame";
  const std::string svg = loss_curve_svg({row("train", 1, 1e4)}, first + " " + second);
  EXPECT_NE(svg.find(">" + first + "</text>"), std::string::npos) << svg.substr(0, 800);
  EXPECT_NE(svg.find(">" + second + "</text>"), std::string::npos);
  const std::string short_title = "short, title";
  EXPECT_NE(loss_curve_svg({row("train", 1, 1e4)}, short_title).find(">" + short_title + "</text>"), std::string::npos);
}

TEST(EarlyStopping, StopsAfterPatienceEpochsWithoutImprovement) {
  EarlyStopping es(2);
  EXPECT_TRUE(es.update(10, 0));
  EXPECT_FALSE(es.update(11, 1));
  EXPECT_FALSE(es.should_stop());
  EXPECT_TRUE(es.update(9, 2));  // improvement resets the count
  EXPECT_FALSE(es.update(9, 3));  // equal is not an improvement
  EXPECT_FALSE(es.should_stop());
  EXPECT_FALSE(es.update(std::nan(""), 4));
  EXPECT_TRUE(es.should_stop());
  EXPECT_EQ(es.best_epoch(), 2);
  EXPECT_EQ(es.best(), 9);
  EarlyStopping off(0);
  for (int i = 0; i < 10; ++i) off.update(100 + i, i);
  EXPECT_FALSE(off.should_stop());
}

}  // namespace
}  // namespace rc::train
