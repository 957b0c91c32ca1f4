// EscapeForLog: one pass, the escapes of C string literals.
#include "common/base/log_text.h"

#include <cstdio>

namespace dronerl {

std::string EscapeForLog(std::string_view text, size_t max_bytes) {
  std::string out;
  const std::string_view kept = text.substr(0, max_bytes);
  out.reserve(kept.size());
  for (const char c : kept) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\\') {
      out += "\\\\";
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (byte < 0x20 || byte == 0x7f) {
      char escaped[5];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", byte);
      out += escaped;
    } else {
      out += c;
    }
  }
  if (text.size() > max_bytes) out += "...(" + std::to_string(text.size()) + " bytes)";
  return out;
}

}  // namespace dronerl
