// Status and Expected<T>: how bad data and I/O failures travel through Penumbra without exceptions.
// Programmer misuse (a null pointer, an order out of range) is an assertion instead.
#pragma once

#include <string>
#include <utility>
#include <variant>

namespace penumbra::core {

// The classes match penumbra-bake's exit codes: usage 1, I/O 2, invalid input 3, internal 4.
enum class ErrorClass { kOk = 0, kUsage = 1, kIo = 2, kInvalidInput = 3, kInternal = 4 };

class Status {
 public:
  Status() = default;
  Status(ErrorClass cls, std::string message) : cls_(cls), message_(std::move(message)) {}
  static Status ok() { return {}; }
  static Status usage(std::string m) { return {ErrorClass::kUsage, std::move(m)}; }
  static Status io(std::string m) { return {ErrorClass::kIo, std::move(m)}; }
  static Status invalid(std::string m) { return {ErrorClass::kInvalidInput, std::move(m)}; }
  static Status internal(std::string m) { return {ErrorClass::kInternal, std::move(m)}; }

  bool isOk() const { return cls_ == ErrorClass::kOk; }
  explicit operator bool() const { return isOk(); }
  ErrorClass errorClass() const { return cls_; }
  int exitCode() const { return static_cast<int>(cls_); }
  const std::string& message() const { return message_; }

 private:
  ErrorClass cls_ = ErrorClass::kOk;
  std::string message_;
};

// A value or the Status that explains why there is none.
template <typename T>
class Expected {
 public:
  Expected(T value) : v_(std::move(value)) {}
  Expected(Status error) : v_(std::move(error)) {}

  bool hasValue() const { return std::holds_alternative<T>(v_); }
  explicit operator bool() const { return hasValue(); }
  T& value() & { return std::get<T>(v_); }
  const T& value() const& { return std::get<T>(v_); }
  T&& value() && { return std::get<T>(std::move(v_)); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  // The error; Status::ok() when a value is held.
  Status status() const { return hasValue() ? Status::ok() : std::get<Status>(v_); }

 private:
  std::variant<T, Status> v_;
};

}  // namespace penumbra::core
