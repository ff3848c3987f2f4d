// gyro/result.h: how libgyro reports a recoverable failure.
//
// A function that can fail returns gyro::Result<T>: either a value or a
// gyro::Error, which carries a code from a closed set (gyro::Errc) and a
// message written for a person ("runs/n10_r1.csv:7: expected a number in
// column t_s, got 'abc'"). libgyro never throws for bad input and never
// returns a garbage number in place of an error; the programs map errors to
// exit codes at their edges.
//
//   gyro::Result<gyro::LinearFit> fit = gyro::fit_line(t, y);
//   if (!fit) { std::cerr << fit.error().message << '\n'; return 1; }
//   double slope = fit->slope;
#pragma once

#include <cassert>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace gyro {

/// The closed set of failure kinds. New codes are only ever appended.
enum class Errc {
  invalid_argument = 1,  ///< a parameter outside its documented domain
  too_few_points,        ///< a fit or statistic needs more data than given
  rank_deficient,        ///< a fit whose design matrix is singular (e.g. all t equal)
  parse_error,           ///< malformed input text (file:line in the message)
  missing_metadata,      ///< a required `# key: value` line is absent
  duplicate_run,         ///< two logs with the same samples and round
  io_error,              ///< a file could not be opened, read or written
  protocol_error,        ///< bytes that do not form a valid frame or command
  not_found,             ///< a named thing (file, key, condition) does not exist
};

/// A short stable name of a code ("parse_error"), for logs and JSON.
constexpr std::string_view errc_name(Errc code) noexcept {
  switch (code) {
    case Errc::invalid_argument: return "invalid_argument";
    case Errc::too_few_points: return "too_few_points";
    case Errc::rank_deficient: return "rank_deficient";
    case Errc::parse_error: return "parse_error";
    case Errc::missing_metadata: return "missing_metadata";
    case Errc::duplicate_run: return "duplicate_run";
    case Errc::io_error: return "io_error";
    case Errc::protocol_error: return "protocol_error";
    case Errc::not_found: return "not_found";
  }
  return "unknown";
}

/// A failure: its kind and a message for a person.
struct Error {
  Errc code;
  std::string message;
};

/// Either a T or an Error. Test it with `if (r)` / `r.ok()`; read the value
/// with `*r`, `r->`, or `r.value()` (only when ok), the error with
/// `r.error()` (only when not ok).
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : state_(std::in_place_index<0>, std::move(value)) {}  // NOLINT: implicit by design
  Result(Error error) : state_(std::in_place_index<1>, std::move(error)) {}  // NOLINT

  [[nodiscard]] bool ok() const noexcept { return state_.index() == 0; }
  explicit operator bool() const noexcept { return ok(); }

  T& value() & { assert(ok()); return std::get<0>(state_); }
  const T& value() const& { assert(ok()); return std::get<0>(state_); }
  T&& value() && { assert(ok()); return std::get<0>(std::move(state_)); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

  const Error& error() const& { assert(!ok()); return std::get<1>(state_); }
  Error&& error() && { assert(!ok()); return std::get<1>(std::move(state_)); }

 private:
  std::variant<T, Error> state_;
};

/// Result<void>: success carries nothing.
template <>
class [[nodiscard]] Result<void> {
 public:
  Result() = default;
  Result(Error error) : error_(std::move(error)), ok_(false) {}  // NOLINT

  [[nodiscard]] bool ok() const noexcept { return ok_; }
  explicit operator bool() const noexcept { return ok_; }
  const Error& error() const& { assert(!ok_); return error_; }

 private:
  Error error_{Errc::invalid_argument, {}};
  bool ok_ = true;
};

/// Builds an Error (a shorthand for `gyro::Error{code, std::move(message)}`).
inline Error make_error(Errc code, std::string message) { return Error{code, std::move(message)}; }

}  // namespace gyro
