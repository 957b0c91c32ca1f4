// Fixed goes through printf's own rounding and back (strtod), so the value is exactly the
// decimal that was printed before; nlohmann then prints its shortest round-trip form.
#include "common/base/json.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace dronerl {
namespace {

// Invalid UTF-8 (a file name, say) becomes U+FFFD instead of throwing.
constexpr auto kReplaceInvalid = nlohmann::ordered_json::error_handler_t::replace;

}  // namespace

Json Fixed(double value, int decimals) {
  if (!std::isfinite(value)) return value;
  char text[400];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  if (decimals == 0) return std::strtoll(text, nullptr, 10);
  return std::strtod(text, nullptr);
}

Json Significant(double value, int digits) {
  if (!std::isfinite(value)) return value;
  char text[64];
  std::snprintf(text, sizeof text, "%.*g", digits, value);
  return std::strtod(text, nullptr);
}

std::string JsonLine(const Json& json) {
  if (json.is_object()) {
    std::string out = "{";
    for (auto it = json.begin(); it != json.end(); ++it) {
      if (it != json.begin()) out += ", ";
      out += Json(it.key()).dump(-1, ' ', false, kReplaceInvalid) + ": " + JsonLine(it.value());
    }
    return out + "}";
  }
  if (json.is_array()) {
    std::string out = "[";
    for (size_t i = 0; i < json.size(); ++i) out += (i ? ", " : "") + JsonLine(json[i]);
    return out + "]";
  }
  return json.dump(-1, ' ', false, kReplaceInvalid);
}

std::string JsonIndented(const Json& json) {
  return json.dump(2, ' ', false, kReplaceInvalid) + "\n";
}

}  // namespace dronerl
