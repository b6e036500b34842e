// libFuzzer harness: BVH files (motion/bvh.hpp). parse_bvh on the bytes (the first byte picks
// the strict or the inspect mode); a file that parses goes through forward kinematics of its
// first and last frame and, in strict mode, through clip_from_bvh. There is no BVH writer, so
// no round trip.
#include "fuzz_common.hpp"
#include "motion/bvh.hpp"
#include "motion/clip.hpp"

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
    if (!lenient) (void)rc::motion::clip_from_bvh(b);
  });
}
