// Tests for src/viz/skeleton_animation.cpp: the page is self-contained (no network reference of any
// kind), holds one panel per track after the observed one with the labels escaped, every frame's
// joint positions inside the panel, the frame count and rate the player uses; bad input is an
// rc::Error. The page's behaviour in a browser is checked by `make viewer-check`
// (data_tools/check_viewer.sh: headless Chromium screenshots).
#include "viz/skeleton_animation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "motion/fk.hpp"
#include "motion/temp_dir.hpp"

namespace rc::viz {
namespace {

using rc::testing::fails_with;

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

Pose pose_with(double knee) {
  std::vector<double> rot(96, 0.0);
  rot[3 * 2] = knee;
  return motion::fk_expmap(motion::h36m_skeleton(), rot.data());
}

Animation walk() {
  Animation a;
  a.title = "walk <1> & 2";
  a.fps = 25;
  for (int f = 0; f < 5; ++f) a.observed.push_back(pose_with(0.1 * f));
  a.tracks.push_back({"ground truth (held out)", a.style.truth_color, {pose_with(0.6), pose_with(0.7)}});
  a.tracks.push_back({"prediction", a.style.prediction_color, {pose_with(0.5), pose_with(0.4), pose_with(0.3)}});
  return a;
}

TEST(SkeletonAnimation, SelfContainedPage) {
  const std::string page = render_animation_html(motion::h36m_skeleton(), walk());
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  // Nothing to fetch: no source or link attribute, no CSS url() or import; the only URL is the
  // SVG namespace name, which is never loaded.
  for (const char* fetch : {"src=", "href=", "url(", "@import", "fetch(", "XMLHttpRequest", "<link", "<iframe"})
    EXPECT_EQ(page.find(fetch), std::string::npos) << fetch;
  EXPECT_EQ(count(page, "http"), count(page, "'http://www.w3.org/2000/svg'"));
  EXPECT_EQ(count(page, "<figure>"), 3u);
  for (const char* label : {"<figcaption>observed</figcaption>", "<figcaption>ground truth (held out)</figcaption>",
                            "<figcaption>prediction</figcaption>", "darker: right side, lighter: left side",
                            "<h1>walk &lt;1&gt; &amp; 2</h1>", "id=\"play\"", "id=\"slider\"", "max=\"7\"", "id=\"time\""})
    EXPECT_NE(page.find(label), std::string::npos) << label;
  // 5 observed + the longest track (3) = 8 frames at 25 Hz; 0 ms is the last observed frame.
  EXPECT_NE(page.find("{\"fps\":25.0,\"zero\":4,\"frames\":8,"), std::string::npos);
  EXPECT_NE(page.find("#frame=(\\d+)"), std::string::npos);  // the player reads PAGE#frame=N
  EXPECT_NE(page.find("console.log('reschunk viewer: frame '"), std::string::npos);
}

TEST(SkeletonAnimation, EveryPositionInsideItsPanel) {
  const std::string page = render_animation_html(motion::h36m_skeleton(), walk());
  const size_t at = page.find("\"panels\":");
  ASSERT_NE(at, std::string::npos);
  const std::string panels = page.substr(at, page.find("</script>", at) - at);
  // Frame arrays per panel: observed 5; truth 5 + 2; prediction 5 + 3, each 32 joints x 2 numbers.
  size_t frames = 0, numbers = 0;
  for (size_t p = panels.find("[", panels.find("\"xy\":")); p != std::string::npos; p = panels.find("[", p + 1)) {
    if (panels[p + 1] == '[') continue;  // the list of frames itself
    const size_t end = panels.find(']', p);
    size_t n = 0;
    for (size_t q = p + 1; q < end;) {
      size_t used = 0;
      const double v = std::stod(panels.substr(q), &used);
      EXPECT_TRUE(v >= 0 && v <= (n % 2 ? 320 : 240)) << v;
      ++n;
      q += used + 1;
    }
    EXPECT_EQ(n, 64u);
    numbers += n;
    ++frames;
  }
  EXPECT_EQ(frames, 5u + 7u + 8u);
  EXPECT_EQ(numbers, frames * 64u);
}

TEST(SkeletonAnimation, BadInputIsAnError) {
  const motion::Skeleton& sk = motion::h36m_skeleton();
  EXPECT_TRUE(fails_with([&] { render_animation_html(sk, {}); }, {"no observed frames"}));
  Animation a = walk();
  a.fps = 0;
  EXPECT_TRUE(fails_with([&] { render_animation_html(sk, a); }, {"frame rate"}));
  a = walk();
  a.tracks[1].frames[2][3][0] = std::nan("");
  EXPECT_TRUE(fails_with([&] { render_animation_html(sk, a); }, {"prediction frame 2", "non-finite"}));
  a = walk();
  a.tracks[0].frames.clear();
  EXPECT_TRUE(fails_with([&] { render_animation_html(sk, a); }, {"ground truth (held out)", "no frames"}));
}

}  // namespace
}  // namespace rc::viz
