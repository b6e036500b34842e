// Error handling for the whole project.
//
// Two classes of failure (STYLE: "two error classes"):
//   * rc::Error   -- bad input from outside (files, flags, shapes given by a caller). The message
//                    names the file/line/argument and says what was expected and what was found.
//   * RC_ASSERT   -- an internal invariant. Throws rc::InternalError by default so tests can see
//                    it; an embedded port may redefine RC_ASSERT_FAIL to trap instead.
// Library code never calls abort()/exit(); only the command-line front end turns errors into
// exit codes.
#pragma once

#include <stdexcept>
#include <string>

namespace rc {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& what) : std::logic_error(what) {}
};

[[noreturn]] void fail(const std::string& message);  // throws rc::Error(message)
[[noreturn]] void internal_fail(const char* condition, const char* file, int line,
                                const std::string& message);

}  // namespace rc

#ifndef RC_ASSERT_FAIL
#define RC_ASSERT_FAIL(cond, msg) ::rc::internal_fail(cond, __FILE__, __LINE__, (msg))
#endif

// Internal invariant check; `msg` is only evaluated on failure.
#define RC_ASSERT(cond, msg)            \
  do {                                  \
    if (!(cond)) RC_ASSERT_FAIL(#cond, msg); \
  } while (0)
