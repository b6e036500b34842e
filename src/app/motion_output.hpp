// The one rule every motion writer (convert, predict) applies to its output name: the extension
// picks the format (.bvh = BVH, .txt = expmap text, .csv = CSV, any case), or convert's --to; a
// name with another extension (or none) is refused with this list before anything is computed.
// Standard output ("-", "/dev/stdout", io/atomic_file.hpp) has no extension and is CSV unless --to
// says otherwise.
#pragma once

#include <string>

namespace rc::app {

enum class MotionFormat { bvh, expmap, csv };

// `to`: "" or bvh / expmap / csv (convert's --to; predict has none: to_flag = false). rc::Error
// naming --out (and --to) when the two disagree, or when neither names a format.
MotionFormat motion_output_format(const std::string& out, const std::string& to, bool to_flag);

const char* motion_format_name(MotionFormat f);  // "bvh", "expmap", "csv"

}  // namespace rc::app
