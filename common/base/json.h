// The one JSON writer for JSON that dronerl builds by hand (evaluation reports, bench results,
// town figures, endpoints.json): nlohmann's ordered_json, so keys stay in the order they are
// set and every string is escaped. Protobuf messages (the status report) go through
// protobuf's own JSON printer instead.
// Numbers: a figure that used to be printed with a fixed number of decimals goes in through
// Fixed(value, decimals), which keeps exactly the number printf's %.Nf gave (40.0000 now reads
// 40.0, the same value), or Significant (%g, an ostream's default); counts go in as integers. NaN
// and infinities become null.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace dronerl {

using Json = nlohmann::ordered_json;

// `value` rounded to `decimals` places as printf's "%.*f" rounds it; with 0 decimals an
// integer (as "%.0f" printed it). Non-finite values stay as they are (they print as null).
Json Fixed(double value, int decimals);

// `value` to `digits` significant digits, as printf's "%.*g" (and an ostream's default six)
// rounds it.
Json Significant(double value, int digits = 6);

// One line, `"key": value` pairs separated by ", " (the layout the hand-written JSON had).
std::string JsonLine(const Json& json);

// Indented by two spaces, one key per line, ending in a newline.
std::string JsonIndented(const Json& json);

}  // namespace dronerl
