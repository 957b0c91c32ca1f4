// An exact text key of an options struct, driven by its Visit() (config_fields.h): every field
// in declaration order, numbers by their bits, so two structs get the same key exactly when
// every field is equal. For caches keyed on options (the env factory's shared World): unlike
// the YAML text, it does not depend on a writer's formatting or precision. Header only; no
// state; any thread.
#pragma once

#include <bit>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace dronerl {
namespace options_key {

// Appends "name=value;" per field, "name{...}" per section and "name[{...}...]" per list.
class KeyWriter {
 public:
  explicit KeyWriter(std::string& out) : out_(out) {}

  template <class T, class... Checks>
  void Field(const char* name, const T& value, Checks...) {
    out_ += name;
    out_ += '=';
    Append(value);
    out_ += ';';
  }
  template <class S>
  void Section(const char* name, S& section) {
    out_ += name;
    out_ += '{';
    section.Visit(*this);
    out_ += '}';
  }
  template <class S>
  void List(const char* name, std::vector<S>& items) {
    out_ += name;
    out_ += '[';
    for (S& item : items) {
      out_ += '{';
      item.Visit(*this);
      out_ += '}';
    }
    out_ += ']';
  }

 private:
  void Append(const std::string& s) {
    out_ += std::to_string(s.size());  // length first: no value can fake a separator
    out_ += ':';
    out_ += s;
  }
  void Append(double d) { out_ += std::to_string(std::bit_cast<uint64_t>(d)); }
  template <class T>
  void Append(const std::vector<T>& v) {
    out_ += '(';
    for (const T& x : v) {
      Append(x);
      out_ += ',';
    }
    out_ += ')';
  }
  template <class T>
  requires std::is_integral_v<T>
  void Append(T v) { out_ += std::to_string(v); }

  std::string& out_;
};

}  // namespace options_key

// The key of `options`: equal keys exactly when every visited field is equal (a double by its
// bits, so -0.0 and 0.0 differ, which only costs a cache miss).
template <class S>
std::string OptionsKey(const S& options) {
  std::string key;
  options_key::KeyWriter writer(key);
  const_cast<S&>(options).Visit(writer);  // Visit is shared with the reader; the key only reads
  return key;
}

}  // namespace dronerl
