// SPDX-License-Identifier: MIT
// Exceptions of the ussr core and the precondition macro (Drake style).
#pragma once
#include <sstream>
#include <stdexcept>
#include <string>

namespace ussr {

/// Base class of every error the core raises on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A robot or simulation description is malformed; carries the file and line.
class DescriptionError : public Error {
 public:
  DescriptionError(const std::string& file, int line, const std::string& what);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  ///< 1-based line, 0 when unknown.
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  int line_;
  std::string reason_;
};

/// ODE reported an error or the world became unusable after a failed step.
class PhysicsError : public Error {
 public:
  using Error::Error;
};

/// A module controller failed (crash, hang, bad packet) in strict mode, or never connected.
class ControllerError : public Error {
 public:
  using Error::Error;
};

namespace detail {
inline void append(std::ostringstream&) {}
template <class T, class... R>
void append(std::ostringstream& os, const T& v, const R&... rest) {
  os << v;
  append(os, rest...);
}
}  // namespace detail

/// Build a message from any streamable values.
template <class... A>
std::string cat(const A&... a) {
  std::ostringstream os;
  detail::append(os, a...);
  return os.str();
}

}  // namespace ussr

/// Throw std::invalid_argument with the condition text and the offending values unless cond holds.
#define USSR_THROW_UNLESS(cond, ...)                                    \
  do {                                                                  \
    if (!(cond)) throw std::invalid_argument(::ussr::cat(__VA_ARGS__)); \
  } while (0)

/// Throw std::out_of_range unless 0 <= index < size.
#define USSR_CHECK_INDEX(index, size, what)                                                              \
  do {                                                                                                   \
    if ((index) < 0 || (index) >= (size))                                                                \
      throw std::out_of_range(::ussr::cat(what, " index ", (index), " out of range [0, ", (size), ")")); \
  } while (0)
