// libFuzzer harness: BVH files (motion/bvh.hpp) and the BVH writer (motion/bvh_writer.hpp).
// parse_bvh on the bytes (the first byte picks the strict or the inspect mode); a file that
// parses goes through forward kinematics of its first and last frame and, in strict mode,
// through clip_from_bvh. A file that parses and that format_bvh can write (it refuses what BVH
// cannot hold: non-finite values, names with control bytes, ...) is written and parsed again
// in the same mode: the same joints (names, parents, offsets, channels, columns), End Sites,
// frame count, frame time and motion value bits.
#include <cstring>

#include "fuzz_common.hpp"
#include "motion/bvh.hpp"
#include "motion/bvh_writer.hpp"
#include "motion/clip.hpp"

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_vec(const rc::motion::Vec3& a, const rc::motion::Vec3& b) {
  for (int i = 0; i < 3; ++i)
    if (!same_bits(a[i], b[i])) return false;
  return true;
}

void check_same(const rc::motion::BvhFile& a, const rc::motion::BvhFile& b) {
  if (a.joints.size() != b.joints.size() || a.end_sites.size() != b.end_sites.size())
    rc::fuzz::finding("bvh round trip changed the number of joints or End Sites");
  for (size_t j = 0; j < a.joints.size(); ++j) {
    const auto &x = a.joints[j], &y = b.joints[j];
    if (x.name != y.name || x.parent != y.parent || !same_vec(x.offset, y.offset) || x.channels != y.channels ||
        x.first_channel != y.first_channel)
      rc::fuzz::finding("bvh round trip changed joint " + std::to_string(j));
  }
  for (size_t e = 0; e < a.end_sites.size(); ++e)
    if (a.end_sites[e].parent != b.end_sites[e].parent || !same_vec(a.end_sites[e].offset, b.end_sites[e].offset))
      rc::fuzz::finding("bvh round trip changed End Site " + std::to_string(e));
  if (a.frames != b.frames || !same_bits(a.frame_time, b.frame_time) || a.channels_per_frame != b.channels_per_frame ||
      a.motion.size() != b.motion.size())
    rc::fuzz::finding("bvh round trip changed the motion header");
  for (size_t i = 0; i < a.motion.size(); ++i)
    if (!same_bits(a.motion[i], b.motion[i])) rc::fuzz::finding("bvh round trip changed motion value " + std::to_string(i));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const bool lenient = (data[0] & 1) != 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  return rc::fuzz::run([&] {
    const rc::motion::BvhFile b = rc::motion::parse_bvh(text, "fuzz.bvh", lenient);
    if (b.frames > 0) {
      (void)rc::motion::bvh_fk(b, 0);
      (void)rc::motion::bvh_fk(b, b.frames - 1);
    }
    std::string written;
    try {
      written = rc::motion::format_bvh(b, "fuzz.bvh");
    } catch (const rc::Error&) {
      written.clear();  // readable but not writable as it is (e.g. NaN kept by the inspect mode)
    }
    if (!written.empty()) {
      rc::motion::BvhFile again;
      try {
        again = rc::motion::parse_bvh(written, "rewritten.bvh", lenient);
      } catch (const rc::Error& e) {
        rc::fuzz::finding(std::string("format_bvh wrote text parse_bvh refuses: ") + e.what());
      }
      check_same(b, again);
    }
    if (!lenient) (void)rc::motion::clip_from_bvh(b);
  });
}
