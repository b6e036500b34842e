// File extensions compared in one case rule (see file_extension.hpp).
#include "core/file_extension.hpp"

#include <filesystem>

namespace rc::core {

std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');  // ASCII only: no locale
  return e;
}

bool has_extension(const std::string& path, const std::string& ext) { return lower_extension(path) == ext; }

}  // namespace rc::core
