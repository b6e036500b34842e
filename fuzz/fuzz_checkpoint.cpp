// libFuzzer harness: checkpoints (train/checkpoint_file.hpp, checkpoint.hpp). The CRC-32 trailer
// would stop almost every mutation at the checksum, so when the first byte is odd the harness
// first rewrites the header's total size and the trailer to fit the bytes (the fuzzer then
// explores the entry parser); when it is even the bytes go in as they are. A file that decodes
// is encoded and decoded again (same entries, and the same bytes when encoded once more); if it holds a configuration the
// model it describes is built (memory limit 64 MiB) and its weights loaded.
#include "fuzz_common.hpp"
#include "run/checkpoint.hpp"
#include "io/checkpoint_file.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  rc::fuzz::limit_models();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  std::vector<uint8_t> bytes(data + 1, data + size);
  if ((data[0] & 1) != 0 && bytes.size() >= 36) {
    const uint64_t total = bytes.size();
    for (int i = 0; i < 8; ++i) bytes[16 + static_cast<size_t>(i)] = static_cast<uint8_t>(total >> (8 * i));
    const uint32_t crc = rc::io::crc32(bytes.data(), bytes.size() - 4);
    for (int i = 0; i < 4; ++i) bytes[bytes.size() - 4 + static_cast<size_t>(i)] = static_cast<uint8_t>(crc >> (8 * i));
  }
  return rc::fuzz::run([&] {
    const rc::core::Bundle f = rc::io::decode_checkpoint(bytes, "fuzz.ckpt");
    const std::vector<uint8_t> again = rc::io::encode_checkpoint(f);
    rc::core::Bundle g;
    try {
      g = rc::io::decode_checkpoint(again, "rewritten.ckpt");
    } catch (const rc::Error& e) {
      rc::fuzz::finding(std::string("encode_checkpoint wrote bytes the decoder refuses: ") + e.what());
    }
    if (g.names() != f.names() || rc::io::encode_checkpoint(g) != again) rc::fuzz::finding("checkpoint round trip changed it");
    auto model = rc::run::load_model(f);
    (void)model;
  });
}
