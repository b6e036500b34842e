// BVH reader over a position-tracking cursor (line/col) and the column-vector FK of
// docs/skeletons.md "BVH skeletons". Flat arrays out: joints in file order with parent indices,
// End Sites separately, motion as frames x channels. Every malformed input is an rc::Error
// "file:line:col: expected ..., found ...". The hierarchy is read with an explicit stack of open
// joints (no recursion per level); joint count, End Site count and depth are checked against
// kMaxBvh* and the frame count against the bytes left before anything is allocated.
#include "motion/bvh.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string_view>

#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/number_text.hpp"
#include "core/quote.hpp"
#include "io/atomic_file.hpp"
#include "motion/text_io.hpp"

namespace rc::motion {

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

// A token of the file in a message: escaped and cut (core/quote.hpp); "end of file" if empty.
std::string quoted(std::string_view tok) {
  if (tok.empty()) return "end of file";
  return core::quote_untrusted(tok);
}

struct Token {
  std::string_view text;  // empty at end of file
  int line = 1, col = 1;
};

// Walks the text keeping 1-based line and column of the read position.
class Cursor {
 public:
  Cursor(const std::string& text, const std::string& name) : text_(text), name_(name) {}

  [[noreturn]] void fail_at(int line, int col, const std::string& msg) const {
    rc::fail(name_ + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " + msg);
  }
  [[noreturn]] void fail_tok(const Token& t, const std::string& expected) const {
    fail_at(t.line, t.col, "expected " + expected + ", found " + quoted(t.text));
  }

  void advance() {
    if (text_[pos_] == '\n') {
      ++line_;
      col_ = 1;
    } else {
      ++col_;
    }
    ++pos_;
  }
  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) advance();
  }
  Token next() {
    skip_space();
    Token t{{}, line_, col_};
    const size_t b = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) advance();
    t.text = std::string_view(text_).substr(b, pos_ - b);
    return t;
  }
  // The rest of the current line (leading/trailing blanks removed); the cursor moves past it.
  Token rest_of_line() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) advance();
    Token t{{}, line_, col_};
    const size_t b = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n') advance();
    std::string_view s = std::string_view(text_).substr(b, pos_ - b);
    while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
    t.text = s;
    return t;
  }
  void expect(const char* word) {
    const Token t = next();
    if (t.text != word) fail_tok(t, std::string("'") + word + "'");
  }
  double number(const char* what) {
    const Token t = next();
    double v = 0.0;
    if (!parse_finite_double(t.text, &v)) fail_tok(t, std::string("a finite number (") + what + ")");
    return v;
  }
  size_t pos() const { return pos_; }
  size_t size() const { return text_.size(); }
  int line() const { return line_; }
  int col() const { return col_; }
  const std::string& text() const { return text_; }
  const std::string& name() const { return name_; }

 private:
  const std::string& text_;
  const std::string& name_;
  size_t pos_ = 0;
  int line_ = 1, col_ = 1;
};

bool channel_from_name(std::string_view s, BvhChannel* c) {
  static const char* names[6] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
  for (int i = 0; i < 6; ++i)
    if (s == names[i]) {
      *c = static_cast<BvhChannel>(i);
      return true;
    }
  return false;
}

class Parser {
 public:
  Parser(const std::string& text, const std::string& name, bool allow_nonfinite)
      : cur_(text, name), allow_nonfinite_(allow_nonfinite) {}

  BvhFile parse() {
    out_.source = cur_.name();
    cur_.expect("HIERARCHY");
    while (true) {
      const Token t = cur_.next();
      if (!t.text.empty() && t.text.front() == '#') {  // a comment line outside the joints (bvh_writer's unit line)
        cur_.rest_of_line();
      } else if (t.text == "ROOT") {
        parse_hierarchy(t);
      } else if (t.text == "MOTION") {
        if (out_.joints.empty()) cur_.fail_tok(t, "'ROOT' (a hierarchy with at least one joint)");
        break;
      } else {
        cur_.fail_tok(t, out_.joints.empty() ? "'ROOT'" : "'ROOT' or 'MOTION'");
      }
    }
    out_.channels_per_frame = channels_;
    if (channels_ == 0) cur_.fail_at(cur_.line(), cur_.col(), "the hierarchy declares no channels, expected at least one");
    parse_motion();
    return std::move(out_);
  }

 private:
  // A joint whose closing '}' has not been read yet.
  struct Open {
    int index = 0;
    int keyword_line = 0;
    bool have_offset = false, have_channels = false;
  };

  std::string joint_label(int index) const { return "joint " + core::quote_untrusted(out_.joints[static_cast<size_t>(index)].name); }

  // Reads "NAME" (+ optional "{") after ROOT/JOINT and appends the joint. The joint count is
  // checked against kMaxBvhJoints before the joint is stored.
  Open open_joint(int parent, const Token& keyword) {
    if (out_.joints.size() >= static_cast<size_t>(kMaxBvhJoints))
      cur_.fail_at(keyword.line, keyword.col, "expected at most " + std::to_string(kMaxBvhJoints) + " joints, found more");
    Token name = cur_.rest_of_line();
    bool brace_done = false;
    std::string_view n = name.text;
    if (!n.empty() && n.back() == '{') {  // "JOINT Name {" on one line
      n.remove_suffix(1);
      while (!n.empty() && is_space(n.back())) n.remove_suffix(1);
      brace_done = true;
    }
    if (n.empty()) cur_.fail_at(name.line, name.col, "expected a joint name after " + quoted(keyword.text));
    BvhJoint j;
    j.name = std::string(n);
    j.parent = parent;
    j.first_channel = static_cast<int>(channels_);
    out_.joints.push_back(std::move(j));
    if (!brace_done) cur_.expect("{");
    Open o;
    o.index = static_cast<int>(out_.joints.size()) - 1;
    o.keyword_line = keyword.line;
    return o;
  }

  // One ROOT block, iteratively: `open` is the chain of joints from the ROOT to the one being
  // read, so the nesting depth of the file never reaches the C++ call stack.
  void parse_hierarchy(const Token& root_keyword) {
    std::vector<Open> open;
    open.push_back(open_joint(-1, root_keyword));
    while (!open.empty()) {
      Open& cur = open.back();
      const Token t = cur_.next();
      if (t.text == "OFFSET") {
        if (cur.have_offset) cur_.fail_tok(t, "one OFFSET per joint (second OFFSET in " + joint_label(cur.index) + ")");
        Vec3 o;
        for (int k = 0; k < 3; ++k) o[static_cast<size_t>(k)] = cur_.number("OFFSET component");
        out_.joints[static_cast<size_t>(cur.index)].offset = o;
        cur.have_offset = true;
      } else if (t.text == "CHANNELS") {
        if (cur.have_channels) cur_.fail_tok(t, "one CHANNELS line per joint (second in " + joint_label(cur.index) + ")");
        parse_channels(cur.index);
        cur.have_channels = true;
      } else if (t.text == "JOINT") {
        if (!cur.have_offset) cur_.fail_tok(t, "OFFSET of " + joint_label(cur.index) + " before its children");
        if (open.size() >= static_cast<size_t>(kMaxBvhDepth))
          cur_.fail_at(t.line, t.col, "expected joints nested at most " + std::to_string(kMaxBvhDepth) + " levels deep, found deeper");
        const int parent = cur.index;  // `cur` is invalidated by the push
        open.push_back(open_joint(parent, t));
      } else if (t.text == "End") {
        if (!cur.have_offset) cur_.fail_tok(t, "OFFSET of " + joint_label(cur.index) + " before its End Site");
        parse_end_site(cur.index, t);
      } else if (t.text == "}") {
        if (!cur.have_offset) cur_.fail_tok(t, "OFFSET in " + joint_label(cur.index));
        open.pop_back();
      } else if (t.text == "MOTION" || t.text == "ROOT") {
        cur_.fail_tok(t, "'}' closing " + joint_label(cur.index) + " (opened at line " + std::to_string(cur.keyword_line) + ")");
      } else if (t.text.empty()) {
        cur_.fail_at(t.line, t.col, "unexpected end of file: expected '}' closing " + joint_label(cur.index) + " (opened at line " +
                                        std::to_string(cur.keyword_line) + ")");
      } else {
        cur_.fail_tok(t, "OFFSET, CHANNELS, JOINT, End Site or '}' in " + joint_label(cur.index));
      }
    }
  }

  void parse_channels(int index) {
    const Token t = cur_.next();
    int64_t n = -1;
    const auto res = std::from_chars(t.text.data(), t.text.data() + t.text.size(), n);
    if (t.text.empty() || res.ec != std::errc() || res.ptr != t.text.data() + t.text.size() || n < 0 || n > 6)
      cur_.fail_tok(t, "a channel count from 0 to 6");
    BvhJoint& j = out_.joints[static_cast<size_t>(index)];
    j.first_channel = static_cast<int>(channels_);
    for (int64_t k = 0; k < n; ++k) {
      const Token c = cur_.next();
      BvhChannel ch;
      if (!channel_from_name(c.text, &ch))
        cur_.fail_tok(c, "channel " + std::to_string(k + 1) + " of " + std::to_string(n) +
                             " (Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation)");
      for (BvhChannel prev : j.channels)
        if (prev == ch) cur_.fail_tok(c, "each channel once per joint (duplicate in joint " + core::quote_untrusted(j.name) + ")");
      j.channels.push_back(ch);
    }
    channels_ += n;
  }

  void parse_end_site(int parent, const Token& keyword) {
    if (out_.end_sites.size() >= static_cast<size_t>(kMaxBvhJoints))
      cur_.fail_at(keyword.line, keyword.col, "expected at most " + std::to_string(kMaxBvhJoints) + " End Sites, found more");
    const Token site = cur_.rest_of_line();  // usually "Site"
    bool brace_done = !site.text.empty() && site.text.back() == '{';
    if (!brace_done) cur_.expect("{");
    const Token off = cur_.next();
    if (off.text != "OFFSET") cur_.fail_tok(off, "OFFSET in End Site");
    BvhEndSite e;
    e.parent = parent;
    for (int k = 0; k < 3; ++k) e.offset[static_cast<size_t>(k)] = cur_.number("End Site OFFSET component");
    out_.end_sites.push_back(e);
    const Token close = cur_.next();
    if (close.text != "}") cur_.fail_tok(close, "'}' closing End Site");
  }

  // "Frames: N" and "Frame Time: T", also written "Frames:N", "Frame\tTime:\tT" or "Frame Time:T":
  // a keyword token may carry its value after the colon.
  Token value_after(const Token& keyword_tok, size_t keyword_len) {
    if (keyword_tok.text.size() == keyword_len) return cur_.next();
    Token v = keyword_tok;
    v.text = keyword_tok.text.substr(keyword_len);
    v.col += static_cast<int>(keyword_len);
    return v;
  }

  void parse_motion() {
    Token t = cur_.next();
    if (t.text.substr(0, 7) != "Frames:") cur_.fail_tok(t, "'Frames:'");
    t = value_after(t, 7);
    int64_t frames = -1;
    const auto res = std::from_chars(t.text.data(), t.text.data() + t.text.size(), frames);
    if (t.text.empty() || res.ec != std::errc() || res.ptr != t.text.data() + t.text.size() || frames < 0)
      cur_.fail_tok(t, "a frame count (integer >= 0)");
    const Token frames_tok = t;
    t = cur_.next();
    if (t.text != "Frame") cur_.fail_tok(t, "'Frame Time:'");
    t = cur_.next();
    if (t.text.substr(0, 5) != "Time:") cur_.fail_tok(t, "'Frame Time:'");
    t = value_after(t, 5);
    double ft = 0.0;
    if (!parse_finite_double(t.text, &ft) || !(ft >= kMinBvhFrameTime && ft <= kMaxBvhFrameTime))
      cur_.fail_tok(t, "a frame time in seconds from 1e-06 to 3600");
    out_.frame_time = ft;
    // Refuse absurd counts before allocating: each value needs >= 1 character and 1 separator.
    const Token rest = cur_.rest_of_line();
    if (!rest.text.empty()) cur_.fail_tok(rest, "end of line after the frame time");
    const uint64_t remaining = cur_.size() - cur_.pos();
    const uint64_t per_frame = 2 * static_cast<uint64_t>(channels_);
    if (static_cast<uint64_t>(frames) > remaining / per_frame + 1)
      cur_.fail_at(frames_tok.line, frames_tok.col,
                   "Frames: " + std::to_string(frames) + " cannot fit in the " + std::to_string(remaining) +
                       " bytes left (at least " + std::to_string(per_frame) + " per frame of " + std::to_string(channels_) +
                       " channels): truncated file or wrong frame count");
    const uint64_t points = out_.joints.size() + out_.end_sites.size();  // <= 2 kMaxBvhJoints: no overflow below
    if (static_cast<uint64_t>(frames) > kMaxBvhJointFrames / points)
      cur_.fail_at(frames_tok.line, frames_tok.col,
                   "Frames: " + std::to_string(frames) + " x " + std::to_string(points) +
                       " joints and End Sites, expected at most " + std::to_string(kMaxBvhJointFrames) +
                       " joint-frames (the positions FK computes for them)");
    out_.frames = frames;
    out_.motion.resize(static_cast<size_t>(frames * channels_));
    parse_frames(frames_tok);
  }

  void parse_frames(const Token& frames_tok) {
    const std::string& text = cur_.text();
    size_t pos = cur_.pos();
    if (pos < text.size() && text[pos] == '\n') ++pos;  // end of the Frame Time line
    int line = cur_.line() + 1;
    const int64_t c = channels_;
    for (int64_t f = 0; f < out_.frames; ++f, ++line) {
      // Blank (or blank-looking: spaces, tabs, CR) lines between frames are skipped.
      while (pos < text.size()) {
        size_t q = pos;
        while (q < text.size() && text[q] != '\n' && is_space(text[q])) ++q;
        if (q >= text.size() || text[q] != '\n') break;
        pos = q + 1;
        ++line;
      }
      if (pos >= text.size())
        cur_.fail_at(line, 1, "unexpected end of file: expected " + std::to_string(out_.frames) + " frames (Frames: at line " +
                                  std::to_string(frames_tok.line) + "), found " + std::to_string(f));
      size_t eol = text.find('\n', pos);
      if (eol == std::string::npos) eol = text.size();
      size_t p = pos;
      int64_t k = 0;
      double* row = out_.motion.data() + f * c;
      while (true) {
        while (p < eol && is_space(text[p])) ++p;
        if (p >= eol) break;
        const size_t b = p;
        while (p < eol && !is_space(text[p])) ++p;
        const std::string_view tok(text.data() + b, p - b);
        const int col = static_cast<int>(b - pos) + 1;
        if (k >= c)
          cur_.fail_at(line, col, "expected " + std::to_string(c) + " values on motion line " + std::to_string(f + 1) +
                                      ", found more (extra value " + quoted(tok) + ")");
        double v = 0.0;
        if (!parse_finite_double(tok, &v) && !(allow_nonfinite_ && parse_any_double(tok, &v)))
          cur_.fail_at(line, col, "expected a finite number (frame " + std::to_string(f + 1) + ", channel " + std::to_string(k + 1) +
                                      "), found " + quoted(tok));
        row[k++] = v;
      }
      if (k != c)
        cur_.fail_at(line, static_cast<int>(eol - pos) + 1,
                     "expected " + std::to_string(c) + " values on motion line " + std::to_string(f + 1) + ", found " + std::to_string(k));
      pos = eol + (eol < text.size() ? 1 : 0);
    }
    // Only blank space may follow the last frame.
    size_t p = pos;
    int l = line, col = 1;
    while (p < text.size() && is_space(text[p])) {
      if (text[p] == '\n') {
        ++l;
        col = 1;
      } else {
        ++col;
      }
      ++p;
    }
    if (p < text.size()) {
      size_t e = p;
      while (e < text.size() && !is_space(text[e])) ++e;
      cur_.fail_at(l, col, "end of file after " + std::to_string(out_.frames) + " frames (Frames: at line " +
                               std::to_string(frames_tok.line) + "), found " + quoted(std::string_view(text.data() + p, e - p)));
    }
  }

  Cursor cur_;
  bool allow_nonfinite_;
  BvhFile out_;
  int64_t channels_ = 0;
};

}  // namespace

const char* channel_name(BvhChannel c) {
  switch (c) {
    case BvhChannel::Xposition: return "Xposition";
    case BvhChannel::Yposition: return "Yposition";
    case BvhChannel::Zposition: return "Zposition";
    case BvhChannel::Xrotation: return "Xrotation";
    case BvhChannel::Yrotation: return "Yrotation";
    case BvhChannel::Zrotation: return "Zrotation";
  }
  return "?";
}

const double* BvhFile::frame(int64_t f) const {
  RC_ASSERT(f >= 0 && f < frames, "BvhFile::frame: index out of range");
  return motion.data() + f * channels_per_frame;
}

int BvhFile::find(const std::string& name) const {
  for (size_t j = 0; j < joints.size(); ++j)
    if (joints[j].name == name) return static_cast<int>(j);
  return -1;
}

BvhFile parse_bvh(const std::string& text, const std::string& name, bool allow_nonfinite) {
  Parser p(text, name, allow_nonfinite);
  return p.parse();
}

BvhFile parse_bvh(const std::string& text, const std::string& name) { return parse_bvh(text, name, false); }

BvhFile read_bvh(const std::string& path) { return parse_bvh(read_text_file(path), core::shown_path(path), false); }

Mat3 bvh_local_rotation(const BvhFile& bvh, int joint, int64_t frame) {
  const BvhJoint& j = bvh.joints.at(static_cast<size_t>(joint));
  const double* v = bvh.frame(frame) + j.first_channel;
  Mat3 r = identity3();
  for (size_t k = 0; k < j.channels.size(); ++k) {
    switch (j.channels[k]) {  // composed in listed order: "Z Y X" gives Rz * Ry * Rx
      case BvhChannel::Xrotation: r = mat_mul(r, axis_rotation('X', v[k] * kDegToRad)); break;
      case BvhChannel::Yrotation: r = mat_mul(r, axis_rotation('Y', v[k] * kDegToRad)); break;
      case BvhChannel::Zrotation: r = mat_mul(r, axis_rotation('Z', v[k] * kDegToRad)); break;
      default: break;
    }
  }
  return r;
}

Vec3 bvh_local_translation(const BvhFile& bvh, int joint, int64_t frame) {
  const BvhJoint& j = bvh.joints.at(static_cast<size_t>(joint));
  const double* v = bvh.frame(frame) + j.first_channel;
  // Position channels REPLACE the OFFSET, as Blender's importer reads them: a joint with any
  // position channel sits at its channel values, an axis without a channel at 0.
  Vec3 t{0.0, 0.0, 0.0};
  bool positioned = false;
  for (size_t k = 0; k < j.channels.size(); ++k) {
    const int axis = static_cast<int>(j.channels[k]);
    if (axis > 2) continue;  // rotation
    t[static_cast<size_t>(axis)] = v[k];
    positioned = true;
  }
  return positioned ? t : j.offset;
}

std::vector<Vec3> bvh_fk(const BvhFile& bvh, int64_t frame, std::vector<Mat3>* world_rotations) {
  const size_t n = bvh.joints.size();
  std::vector<Vec3> p(n);
  std::vector<Mat3> w(n);
  for (size_t j = 0; j < n; ++j) {
    const Mat3 rl = bvh_local_rotation(bvh, static_cast<int>(j), frame);
    const Vec3 t = bvh_local_translation(bvh, static_cast<int>(j), frame);
    const int par = bvh.joints[j].parent;
    if (par < 0) {
      p[j] = t;
      w[j] = rl;
    } else {
      const Mat3& wp = w[static_cast<size_t>(par)];
      const Vec3 d = mat_vec(wp, t);  // p_j = p_par + R_par * t_j
      const Vec3& pp = p[static_cast<size_t>(par)];
      p[j] = {pp[0] + d[0], pp[1] + d[1], pp[2] + d[2]};
      w[j] = mat_mul(wp, rl);  // R_j = R_par * R_local
    }
  }
  if (world_rotations) *world_rotations = std::move(w);
  return p;
}

std::vector<Vec3> bvh_fk(const BvhFile& bvh, int64_t frame) { return bvh_fk(bvh, frame, nullptr); }

std::string format_bvh_positions_csv(const BvhFile& bvh, const std::string& what) {
  for (const BvhJoint& j : bvh.joints) {
    bool plain = true;  // no comma, quote, control byte (NUL, line break, ...) or DEL: one CSV field as it is
    for (unsigned char c : j.name) plain = plain && c >= 0x20 && c != 0x7f && c != ',' && c != '"';
    if (!plain)
      rc::fail(bvh.source + ": joint name " + core::quote_untrusted(j.name) + " holds a comma, quote or control byte; cannot write it as a CSV field of " + what);
  }
  // A row is at most 20 digits of frame, the name, three numbers of at most 24 characters and
  // four separators; refuse a CSV the project's own readers would refuse before building it.
  uint64_t row_bytes = 0;
  for (const BvhJoint& j : bvh.joints) row_bytes += j.name.size() + 20 + 3 * 24 + 4;
  const uint64_t frames = static_cast<uint64_t>(bvh.frames);
  if (frames != 0 && row_bytes > core::kMaxInputFileBytes / frames)
    rc::fail(what + ": " + std::to_string(bvh.frames) + " frames of " + std::to_string(bvh.joints.size()) +
             " joints would make a CSV of up to " + std::to_string(frames) + " x " + std::to_string(row_bytes) +
             " bytes, more than the " + std::to_string(core::kMaxInputFileBytes) + " bytes the readers accept");
  std::string out = frame_rate_line(1.0 / bvh.frame_time) + "frame,joint,x,y,z\n";  // the rate, as the clip writers state it
  out.reserve(static_cast<size_t>(frames * row_bytes / 2));
  for (int64_t f = 0; f < bvh.frames; ++f) {
    const std::vector<Vec3> p = bvh_fk(bvh, f);
    for (size_t j = 0; j < p.size(); ++j) {
      out += std::to_string(f);
      out += ',';
      out += bvh.joints[j].name;
      for (int k = 0; k < 3; ++k) {
        const double v = p[j][static_cast<size_t>(k)];
        if (!std::isfinite(v))
          rc::fail(bvh.source + ": frame " + std::to_string(f) + ", joint " + core::quote_untrusted(bvh.joints[j].name) +
                   ": the world position is not finite (the file's OFFSETs and position channels overflow double when summed)");
        out += ',';
        out += core::shortest_text(v);
      }
      out += '\n';
    }
  }
  return out;
}

void write_bvh_positions_csv(const BvhFile& bvh, const std::string& out_path) {
  io::write_file_atomic(out_path, format_bvh_positions_csv(bvh, out_path));
}

}  // namespace rc::motion
