// The outcome of an operation that can fail for expected reasons (a bad message, a checkpoint
// that does not verify, a result that does not fit): a code and a one-line message, in the
// manner of LevelDB's Status. Exceptions stay for start-up and programming errors.
//   Status s = DecodeEnvelope(...);
//   if (!s.ok()) { ++bad_messages; spdlog::warn("dropped: {}", s.message()); }
#pragma once

#include <cstdint>
#include <string>
#include <utility>

namespace dronerl {

class [[nodiscard]] Status {
 public:
  enum class Code : uint8_t {
    kOk = 0,
    kInvalidArgument = 1,  // malformed or out-of-bounds input: a bad message, a wrong size
    kCorruption = 2,       // stored data that does not verify (a torn or altered file)
    kNotFound = 3,         // a file or an entry that is not there
    kIoError = 4,          // the operating system refused (disk full, permissions)
    kMismatch = 5,         // well-formed, but does not fit what it is meant for
  };

  Status() = default;  // ok
  static Status Ok() { return Status(); }
  static Status InvalidArgument(std::string message) {
    return Status(Code::kInvalidArgument, std::move(message));
  }
  static Status Corruption(std::string message) {
    return Status(Code::kCorruption, std::move(message));
  }
  static Status NotFound(std::string message) {
    return Status(Code::kNotFound, std::move(message));
  }
  static Status IoError(std::string message) { return Status(Code::kIoError, std::move(message)); }
  static Status Mismatch(std::string message) {
    return Status(Code::kMismatch, std::move(message));
  }

  bool ok() const { return code_ == Code::kOk; }
  Code code() const { return code_; }
  const std::string& message() const { return message_; }  // "" when ok
  // "ok", or the code's name and the message: "invalid argument: rollout has 0 envs".
  std::string ToString() const;
  // The same status with `context` in front of its message ("checkpoint-5.pb: ...").
  Status WithContext(const std::string& context) const {
    return ok() ? *this : Status(code_, context + ": " + message_);
  }

 private:
  Status(Code code, std::string message) : code_(code), message_(std::move(message)) {}

  Code code_ = Code::kOk;
  std::string message_;
};

const char* StatusCodeName(Status::Code code);  // "ok", "invalid argument", ...

}  // namespace dronerl
