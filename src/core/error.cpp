// Out-of-line throwing helpers (keeps <sstream> out of every header).
#include "core/error.hpp"

#include <sstream>

namespace rc {

void fail(const std::string& message) { throw Error(message); }

void internal_fail(const char* condition, const char* file, int line, const std::string& message) {
  std::ostringstream out;
  out << "internal error at " << file << ":" << line << ": " << condition << " failed";
  if (!message.empty()) out << ": " << message;
  throw InternalError(out.str());
}

}  // namespace rc
