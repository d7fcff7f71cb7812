// Errors as values. Every fallible meshwave function returns a Status (or a
// Result<T>) instead of throwing; the message names the file, frame and element
// involved so that a user can find the problem in their data.
#pragma once

#include <optional>
#include <string>
#include <utility>

namespace meshwave {

// Wire-stable codes: values are never renumbered.
enum class StatusCode : int {
  kOk = 0,
  kInvalidArgument = 1,  // the caller asked for something impossible
  kIoError = 2,          // a file could not be opened, read or written
  kParseError = 3,       // the bytes do not follow the format's syntax
  kInvalidData = 4,      // well-formed but unusable data (NaN, bad index, ...)
  kLimitExceeded = 5,    // a count exceeds a caller-set limit
  kUnsupported = 6,      // valid input using a feature meshwave does not handle
  kCancelled = 7,        // a progress callback asked to stop
};

const char* StatusCodeName(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}
  static Status Ok() { return Status(); }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // "parse error: frame_0003.obj line 12: ..."
  std::string ToString() const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

// A value or the Status explaining why there is none.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit by design
  Result(Status status) : status_(std::move(status)) {}  // NOLINT
  bool ok() const { return status_.ok(); }
  const Status& status() const { return status_; }
  T& value() & { return *value_; }
  const T& value() const& { return *value_; }
  T&& value() && { return std::move(*value_); }
  T* operator->() { return &*value_; }
  const T* operator->() const { return &*value_; }
  T& operator*() & { return *value_; }
  const T& operator*() const& { return *value_; }

 private:
  Status status_;
  std::optional<T> value_;
};

}  // namespace meshwave

#define MESHWAVE_RETURN_IF_ERROR(expr)            \
  do {                                            \
    ::meshwave::Status meshwave_status_ = (expr); \
    if (!meshwave_status_.ok()) return meshwave_status_; \
  } while (0)
