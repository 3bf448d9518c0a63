#pragma once
// The one expected-failure type of the project. A function that can fail for reasons the caller
// must handle (bad input, unknown episode, unreachable pose) returns Expected<T>: a value, or a
// Failure with the ReplyStatus code a service replies with and a reason a person can act on.
// Exceptions are for broken preconditions (bugs) only; a service's kit catches them once, at its
// boundary, and replies STATUS_INTERNAL.
//
//   Expected<Scene> make_scene(int n) {
//     if (n < 1) return Failure::invalid_argument("num_objects must be >= 1, got " + std::to_string(n));
//     return Scene{...};
//   }

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "agdds/msg/common.h"

namespace agdds {

struct Failure {
  msg::ReplyStatus status = msg::STATUS_INTERNAL;
  std::string reason;

  static Failure invalid_argument(std::string why) { return {msg::STATUS_INVALID_ARGUMENT, std::move(why)}; }
  static Failure not_found(std::string why) { return {msg::STATUS_NOT_FOUND, std::move(why)}; }
  static Failure failed_precondition(std::string why) { return {msg::STATUS_FAILED_PRECONDITION, std::move(why)}; }
  static Failure unreachable(std::string why) { return {msg::STATUS_UNREACHABLE, std::move(why)}; }

  /// The same failure with `context` in front of the reason ("candidate 3: " + reason).
  Failure within(const std::string& context) const { return {status, context + reason}; }
};

/// A value or a Failure. value() on a Failure is a broken precondition: it throws
/// std::runtime_error with the reason (what tools want: stop with the reason).
template <class T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : value_(std::move(value)) {}  // NOLINT(google-explicit-constructor): return a value
  Expected(Failure failure) : failure_(std::move(failure)) {}  // NOLINT: return Failure::...

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }

  T& value() & { return checked(), *value_; }
  const T& value() const& { return checked(), *value_; }
  T&& value() && { return checked(), std::move(*value_); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

  /// Precondition: !ok().
  const Failure& failure() const { return failure_; }

 private:
  void checked() const {
    if (!value_) throw std::runtime_error(failure_.reason);
  }
  std::optional<T> value_;
  Failure failure_;
};

/// Success or a Failure, for checks that produce no value.
template <>
class [[nodiscard]] Expected<void> {
 public:
  Expected() = default;
  Expected(Failure failure) : failed_(true), failure_(std::move(failure)) {}  // NOLINT

  bool ok() const { return !failed_; }
  explicit operator bool() const { return ok(); }
  const Failure& failure() const { return failure_; }

 private:
  bool failed_ = false;
  Failure failure_;
};

}  // namespace agdds
