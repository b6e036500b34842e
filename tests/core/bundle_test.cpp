// core::Bundle, the one named-tensor container: typed access with errors naming the source and
// the entry, replacement keeps the position, erase, name rules, and that each file format
// refuses what it cannot store instead of dropping it.
#include "core/bundle.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <limits>

#include "core/error.hpp"
#include "io/checkpoint_file.hpp"
#include "io/tns.hpp"

namespace rc::core {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const rc::Error& e) {
    return e.what();
  }
  return "";
}

TEST(Bundle, TypedEntriesInInsertionOrder) {
  Bundle b;
  b.source = "x.ckpt";
  b.set("w", Tensor(Shape{2}, std::vector<float>{1.5f, -2.0f}));
  b.set_i64_scalar("step", 7);
  b.set_u64("rng/state", {1, 2, 3});
  b.set_text("kind", "model");
  b.set("w", Tensor::scalar(4.0f));   // replaces, keeps the first position
  EXPECT_EQ(b.names(), (std::vector<std::string>{"w", "step", "rng/state", "kind"}));
  EXPECT_EQ(b.type("rng/state"), EntryType::U64);
  EXPECT_EQ(b.f32_scalar("w"), 4.0f);
  EXPECT_EQ(b.i64_scalar("step"), 7);
  EXPECT_EQ(b.u64("rng/state"), (std::vector<uint64_t>{1, 2, 3}));
  EXPECT_EQ(b.text("kind"), "model");
  EXPECT_NE(error_of([&] { b.f32("kind"); }).find("x.ckpt: entry 'kind' is text, expected f32"), std::string::npos);
  EXPECT_NE(error_of([&] { b.u64("nope"); }).find("x.ckpt: no entry named 'nope' (expected u64)"), std::string::npos);
  b.erase("step");
  b.erase("absent");
  EXPECT_EQ(b.names(), (std::vector<std::string>{"w", "rng/state", "kind"}));
  EXPECT_FALSE(b.has("step"));
}

TEST(Bundle, StateEntriesAreCheckedInOneWording) {
  Bundle b;
  b.source = "state.tns";
  b.set("w", Tensor(Shape{2, 3}, 0.5f));
  b.set("bad", Tensor(Shape{2}, std::vector<float>{1.0f, std::numeric_limits<float>::quiet_NaN()}));
  b.set_i64_scalar("steps", 3);
  EXPECT_EQ(state_f32(b, "w", Shape{2, 3}, "the model").shape(), (Shape{2, 3}));
  EXPECT_EQ(error_of([&] { state_f32(b, "v", Shape{2, 3}, "the blob"); }),
            "state.tns: state entry 'v' is missing (needed for the blob)");
  EXPECT_EQ(error_of([&] { state_f32(b, "w", Shape{3, 2}, "the model"); }),
            "state.tns: state entry 'w' has shape [2, 3], the model needs [3, 2]");
  EXPECT_EQ(error_of([&] { state_f32(b, "bad", Shape{2}, "the model"); }),
            "state.tns: state entry 'bad' holds NaN at element 1 (of [2]); a model's weights and buffers must be finite");
  b.set("big", Tensor(Shape{1, 2}, std::vector<float>{-std::numeric_limits<float>::infinity(), 0.0f}));
  EXPECT_NE(error_of([&] { state_f32(b, "big", Shape{1, 2}, "the blob"); }).find("'big' holds -inf at element 0 (of [1, 2])"),
            std::string::npos);
  EXPECT_NE(error_of([&] { state_f32(b, "steps", Shape{}, "the model"); }).find("entry 'steps' is i64, expected f32"),
            std::string::npos);
  EXPECT_EQ(error_of([&] { require_state_entry(b, "steps", "the model"); }), "");
  EXPECT_EQ(error_of([&] { require_state_entry(b, "count", "the model"); }),
            "state.tns: state entry 'count' is missing (needed for the model)");
}

TEST(Bundle, NamesAreRestricted) {
  Bundle b;
  EXPECT_THROW(b.set_text("has space", "x"), rc::Error);
  EXPECT_THROW(b.set_u64("", {}), rc::Error);
  EXPECT_THROW(b.set_i64_scalar(std::string(Bundle::kMaxNameBytes + 1, 'a'), 1), rc::Error);
  b.set_i64_scalar(std::string(Bundle::kMaxNameBytes, 'a'), 1);
}

TEST(Bundle, EachFormatRefusesWhatItCannotStore) {
  Bundle with_text;
  with_text.set_text("config", "a = 1");
  EXPECT_NE(error_of([&] { io::format_tns(with_text); }).find("'config' is text"), std::string::npos);
  Bundle with_comment;
  with_comment.set_i64_scalar("k", 1);
  with_comment.comments.push_back("provenance");
  EXPECT_NE(error_of([&] { io::encode_checkpoint(with_comment); }).find("no comments"), std::string::npos);
  with_comment.comments.clear();
  const Bundle back = io::decode_checkpoint(io::encode_checkpoint(with_comment), "mem");
  EXPECT_EQ(back.i64_scalar("k"), 1);
}

}  // namespace
}  // namespace rc::core
