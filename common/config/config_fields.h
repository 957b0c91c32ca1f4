// The field-visitor mechanism behind every options struct: a section lists its fields once,
// in `template <class V> void Visit(V& v)`, and the same list drives YAML reading (with
// validation), YAML writing (the resolved config) and --set overrides.
//
//   struct DroneOptions {
//     double max_speed_mps = 5.0;  // fastest speed the controller allows
//     template <class V> void Visit(V& v) { v.Field("max_speed_mps", max_speed_mps, Positive()); }
//   };
//
// A check is a callable taking the value and returning "" when it is fine, or the problem
// ("must be > 0"). Cross-field checks live in an optional `void Validate() const` that throws
// ConfigError naming the key.
#pragma once

#include <cmath>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace dronerl {

// A configuration error: the key, its value and what is wrong. The loader adds the file.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& key, const std::string& value, const std::string& problem)
      : std::runtime_error(key + " = " + value + ": " + problem), key_(key) {}
  explicit ConfigError(const std::string& message) : std::runtime_error(message) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

template <class T>
std::string ToConfigString(const T& value) {
  std::ostringstream out;
  if constexpr (std::is_same_v<T, bool>) {
    out << (value ? "true" : "false");
  } else if constexpr (std::is_same_v<T, std::vector<int>>) {
    out << "[";
    for (size_t i = 0; i < value.size(); ++i) out << (i ? ", " : "") << value[i];
    out << "]";
  } else {
    out << value;
  }
  return out.str();
}

// Checks ---------------------------------------------------------------------------------------

inline auto Positive() {
  return [](auto v) -> std::string {
    return (std::isfinite(static_cast<double>(v)) && v > 0) ? "" : "must be > 0";
  };
}
inline auto NonNegative() {
  return [](auto v) -> std::string {
    return (std::isfinite(static_cast<double>(v)) && v >= 0) ? "" : "must be >= 0";
  };
}
inline auto Finite() {
  return [](auto v) -> std::string {
    return std::isfinite(static_cast<double>(v)) ? "" : "must be a finite number";
  };
}
// lo <= v <= hi.
inline auto InRange(double lo, double hi) {
  return [lo, hi](auto v) -> std::string {
    const double d = static_cast<double>(v);
    if (std::isfinite(d) && d >= lo && d <= hi) return "";
    return "must be in [" + ToConfigString(lo) + ", " + ToConfigString(hi) + "]";
  };
}
inline auto OneOf(std::initializer_list<const char*> choices) {
  std::vector<std::string> allowed(choices.begin(), choices.end());
  return [allowed](const std::string& v) -> std::string {
    std::string list;
    for (const auto& a : allowed) {
      if (a == v) return "";
      list += (list.empty() ? "" : ", ") + a;
    }
    return "must be one of: " + list;
  };
}
// Every element > 0 and at least one element.
inline auto PositiveList() {
  return [](const std::vector<int>& v) -> std::string {
    if (v.empty()) return "must have at least one element";
    for (int x : v)
      if (x <= 0) return "every element must be > 0";
    return "";
  };
}

// Empty, or [A, B] with 0 <= A <= B: an inclusive range of seeds.
inline auto SeedRange() {
  return [](const std::vector<int>& v) -> std::string {
    if (v.empty()) return "";
    if (v.size() != 2) return "must be empty or [first, last]";
    if (v[0] < 0 || v[1] < v[0]) return "must be [first, last] with 0 <= first <= last";
    return "";
  };
}

}  // namespace dronerl
