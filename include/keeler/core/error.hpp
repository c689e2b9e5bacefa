// keeler/core/error.hpp — the library's exception types.
//
// One root type, keeler::error, so a caller can catch everything keeler
// throws in one place. Bad input (a negative mass, e >= 1 where an ellipse is
// required, a non-finite state, a step size <= 0) throws invalid_input with a
// message naming the value and the rule it breaks; numerical failure (a solver
// that does not converge) throws numerical_failure; a file that is not ours or
// is truncated throws file_error.
#pragma once

#include <keeler/core/config.hpp>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

KEELER_NAMESPACE_BEGIN

/// Root of every exception keeler throws.
class error : public std::runtime_error {
 public:
  explicit error(const std::string& what) : std::runtime_error(what) {}
};

/// An argument breaks a documented rule; the message names value and rule.
class invalid_input : public error {
 public:
  explicit invalid_input(const std::string& what) : error(what) {}
};

/// A numerical method failed (no convergence, step underflow).
class numerical_failure : public error {
 public:
  explicit numerical_failure(const std::string& what) : error(what) {}
};

/// A file is missing, is not in the format it claims, or is truncated.
class file_error : public error {
 public:
  explicit file_error(const std::string& what) : error(what) {}
};

namespace detail {

/// Formats a value with enough digits to reproduce it (17 significant).
template <class T>
std::string format_value(const T& value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

/// Throws invalid_input "<where>: <name> = <value> <rule>" unless ok.
template <class T>
void require(bool ok, std::string_view where, std::string_view name, const T& value, std::string_view rule) {
  if (!ok) {
    std::string msg;
    msg.append(where).append(": ").append(name).append(" = ");
    msg.append(format_value(value)).append(" ").append(rule);
    throw invalid_input(msg);
  }
}

/// Throws invalid_input unless value is finite.
template <class T>
void require_finite(std::string_view where, std::string_view name, const T& value) {
  using std::isfinite;
  require(isfinite(value), where, name, value, "must be finite");
}

}  // namespace detail

KEELER_NAMESPACE_END
