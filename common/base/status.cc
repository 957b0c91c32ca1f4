#include "common/base/status.h"

namespace dronerl {

const char* StatusCodeName(Status::Code code) {
  switch (code) {
    case Status::Code::kOk:
      return "ok";
    case Status::Code::kInvalidArgument:
      return "invalid argument";
    case Status::Code::kCorruption:
      return "corruption";
    case Status::Code::kNotFound:
      return "not found";
    case Status::Code::kIoError:
      return "io error";
    case Status::Code::kMismatch:
      return "mismatch";
  }
  return "unknown";
}

std::string Status::ToString() const {
  return ok() ? "ok" : std::string(StatusCodeName(code_)) + ": " + message_;
}

}  // namespace dronerl
