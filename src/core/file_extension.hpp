// The one rule by which every command tells a file's kind from its name: the extension is the
// file name's text from its last '.' (std::filesystem::path::extension), and it is compared
// without regard to ASCII case, so "clip.BVH" is a BVH file and "fig.SVG" an SVG figure.
#pragma once

#include <string>

namespace rc::core {

// The extension of `path` in lower case, with its dot: ".bvh" for "takes/Walk.BVH", "" for a
// name without one ("README", ".hidden", "dir/").
std::string lower_extension(const std::string& path);
// Whether `path` has the extension `ext` (lower case, with its dot, e.g. ".csv").
bool has_extension(const std::string& path, const std::string& ext);

}  // namespace rc::core
