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
  } else if constexpr (std::is_same_v<T, std::vector<int>> ||
                       std::is_same_v<T, std::vector<double>>) {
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
// lo < v <= hi (a fraction that may not be 0).
inline auto InOpenClosed(double lo, double hi) {
  return [lo, hi](auto v) -> std::string {
    const double d = static_cast<double>(v);
    if (std::isfinite(d) && d > lo && d <= hi) return "";
    return "must be in (" + ToConfigString(lo) + ", " + ToConfigString(hi) + "]";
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

// Exactly three finite numbers: a vector in x, y, z.
inline auto Vector3() {
  return [](const std::vector<double>& v) -> std::string {
    if (v.size() != 3) return "must be [x, y, z]: three numbers";
    for (double x : v)
      if (!std::isfinite(x)) return "every element must be a finite number";
    return "";
  };
}

// [x, y, z] of length 1 (within 1e-3, so rounded decimals pass; users normalise it).
inline auto UnitVector3() {
  return [](const std::vector<double>& v) -> std::string {
    if (const std::string problem = Vector3()(v); !problem.empty()) return problem;
    const double norm = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (std::abs(norm - 1.0) > 1e-3)
      return "must be a unit vector (its length is " + ToConfigString(norm) + ")";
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
