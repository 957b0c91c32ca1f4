// Reading and writing any options struct as YAML, driven by its Visit() (config_fields.h):
// YAML text or file -> `--set` overrides applied to the tree -> fields read and checked ->
// each section's Validate(). The whole program's Config (common/app/config.h) is one root;
// a library or its test reads only its own top-level section of the same file.
//
// Errors are ConfigError with one line naming the source (file, "--set"), the key, the value
// and the problem. A missing key keeps its default; an unknown key inside a section read is an
// error. Stateless; any thread.
#pragma once

#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "common/config/config_fields.h"

namespace dronerl {

// The YAML document of `path`; throws ConfigError ("PATH: cannot open config file", "PATH: not
// valid YAML: ...").
YAML::Node LoadYamlFile(const std::string& path);

// The YAML document of `text`; `source` names it in the error.
YAML::Node ParseYamlText(const std::string& text, const std::string& source);

// "a.b.c=value" -> root[a][b][c] = value (parsed as YAML, so lists work too); in order.
void ApplyOverrides(YAML::Node& root, const std::vector<std::string>& overrides);

namespace options_yaml {

template <class T>
struct TypeName {
  static const char* Get() {
    if constexpr (std::is_same_v<T, bool>) return "a boolean (true/false)";
    if constexpr (std::is_integral_v<T>) return "an integer";
    if constexpr (std::is_floating_point_v<T>) return "a number";
    if constexpr (std::is_same_v<T, std::string>) return "a string";
    if constexpr (std::is_same_v<T, std::vector<int>>) return "a list of integers";
    if constexpr (std::is_same_v<T, std::vector<double>>) return "a list of numbers";
    return "a value";
  }
};

// Calls s.Validate() where a section defines one.
template <class S>
void ValidateIfPresent(const S& s) {
  if constexpr (requires { s.Validate(); }) s.Validate();
}

// A node as one line of text, for error messages.
std::string Describe(const YAML::Node& node);

// Reads fields from one YAML map; remembers which keys it used so leftovers are errors.
class YamlReader {
 public:
  YamlReader(YAML::Node node, std::string prefix) : node_(std::move(node)), prefix_(prefix) {
    if (node_ && !node_.IsNull() && !node_.IsMap())
      throw ConfigError(prefix_.empty() ? "(top level)" : prefix_.substr(0, prefix_.size() - 1),
                        Describe(node_), "must be a mapping of keys to values");
  }

  template <class T, class... Checks>
  void Field(const char* name, T& value, Checks... checks) {
    used_.insert(name);
    const std::string key = prefix_ + name;
    if (node_ && node_.IsMap() && node_[name]) {
      const YAML::Node child = node_[name];
      try {
        if constexpr (std::is_same_v<T, std::vector<int>> ||
                      std::is_same_v<T, std::vector<double>>) {
          if (!child.IsSequence()) throw YAML::Exception(YAML::Mark(), "not a sequence");
          value = child.as<T>();
        } else {
          if (!child.IsScalar()) throw YAML::Exception(YAML::Mark(), "not a scalar");
          value = child.as<T>();
        }
      } catch (const YAML::Exception&) {
        throw ConfigError(key, Describe(child), std::string("must be ") + TypeName<T>::Get());
      }
    }
    (Check(key, value, checks), ...);
  }

  template <class S>
  void Section(const char* name, S& section) {
    used_.insert(name);
    YAML::Node child;
    if (node_ && node_.IsMap() && node_[name]) child = node_[name];
    YamlReader sub(child, prefix_ + name + ".");
    section.Visit(sub);
    sub.RejectUnknownKeys();
    ValidateIfPresent(section);
  }

  // A list of sections (e.g. env.sensors.range): each element a mapping read like a section,
  // named key[i] in errors. A missing key keeps the default list; a given one replaces it.
  template <class S>
  void List(const char* name, std::vector<S>& items) {
    used_.insert(name);
    if (!node_ || !node_.IsMap() || !node_[name]) return;
    const std::string key = prefix_ + name;
    const YAML::Node child = node_[name];
    if (!child.IsSequence()) throw ConfigError(key, Describe(child), "must be a list of mappings");
    std::vector<S> read;
    for (size_t i = 0; i < child.size(); ++i) {
      const std::string element = key + "[" + std::to_string(i) + "]";
      if (!child[i].IsMap()) throw ConfigError(element, Describe(child[i]), "must be a mapping");
      S item;
      YamlReader sub(child[i], element + ".");
      item.Visit(sub);
      sub.RejectUnknownKeys();
      ValidateIfPresent(item);
      read.push_back(std::move(item));
    }
    items = std::move(read);
  }

  void RejectUnknownKeys() const;

 private:
  template <class T, class C>
  void Check(const std::string& key, const T& value, const C& check) {
    const std::string problem = check(value);
    if (!problem.empty()) throw ConfigError(key, ToConfigString(value), problem);
  }

  YAML::Node node_;
  std::string prefix_;
  std::set<std::string> used_;
};

// Writes every field into a YAML map, in declaration order (doubles with 17 digits, so that
// reading the text back gives the same bits).
class YamlWriter {
 public:
  explicit YamlWriter(YAML::Emitter& out) : out_(out) {}
  template <class T, class... Checks>
  void Field(const char* name, T& value, Checks...) {
    out_ << YAML::Key << name << YAML::Value;
    if constexpr (std::is_same_v<T, std::vector<int>>) {
      out_ << YAML::Flow << value;
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      out_ << YAML::Flow << YAML::Precision(17) << value;
    } else if constexpr (std::is_floating_point_v<T>) {
      out_ << YAML::Precision(17) << value;
    } else {
      out_ << value;
    }
  }
  template <class S>
  void Section(const char* name, S& section) {
    out_ << YAML::Key << name << YAML::Value << YAML::BeginMap;
    section.Visit(*this);
    out_ << YAML::EndMap;
  }
  template <class S>
  void List(const char* name, std::vector<S>& items) {
    out_ << YAML::Key << name << YAML::Value << YAML::BeginSeq;
    for (S& item : items) {
      out_ << YAML::Flow << YAML::BeginMap;
      item.Visit(*this);
      out_ << YAML::EndMap;
    }
    out_ << YAML::EndSeq;
  }

 private:
  YAML::Emitter& out_;
};

// Runs `read` with the overrides applied to `root`; a ConfigError or YAML error comes back as
// one ConfigError prefixed with the source ("SOURCE (with --set)" when there were overrides).
template <class Read>
void ReadWithOverrides(YAML::Node root, const std::string& source,
                       const std::vector<std::string>& overrides, Read read) {
  std::string where = source;
  try {
    if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    ApplyOverrides(root, overrides);
    if (!overrides.empty()) where = source + " (with --set)";
    read(root);
  } catch (const ConfigError& e) {
    throw ConfigError(where + ": " + e.what());
  } catch (const YAML::Exception& e) {
    throw ConfigError(where + ": " + e.what());
  }
}

}  // namespace options_yaml

// The whole document `root` as S: every top-level key must be one of S's fields or sections.
template <class S>
S ReadOptions(YAML::Node root, const std::string& source,
              const std::vector<std::string>& overrides = {}) {
  S options;
  options_yaml::ReadWithOverrides(root, source, overrides, [&](const YAML::Node& tree) {
    options_yaml::YamlReader reader(tree, "");
    options.Visit(reader);
    reader.RejectUnknownKeys();
  });
  return options;
}

// Only the top-level section `name` of `root` as S (keys named "name.field" in errors); the
// document's other sections belong to other libraries and are not read. Overrides address the
// whole document ("env.town.seed=3").
template <class S>
S ReadOptionsSection(YAML::Node root, const char* name, const std::string& source,
                     const std::vector<std::string>& overrides = {}) {
  S options;
  options_yaml::ReadWithOverrides(root, source, overrides, [&](const YAML::Node& tree) {
    options_yaml::YamlReader reader(tree, "");
    reader.Section(name, options);
  });
  return options;
}

// ReadOptionsSection of a file, and of YAML text (`source` names it in errors).
template <class S>
S LoadOptionsSection(const std::string& path, const char* name,
                     const std::vector<std::string>& overrides = {}) {
  return ReadOptionsSection<S>(LoadYamlFile(path), name, path, overrides);
}
template <class S>
S ParseOptionsSection(const std::string& yaml_text, const char* name, const std::string& source,
                      const std::vector<std::string>& overrides = {}) {
  return ReadOptionsSection<S>(ParseYamlText(yaml_text, source), name, source, overrides);
}

// Every field of `options` as a YAML map, in declaration order, ending in a newline;
// ReadOptions<S>(ParseYamlText(OptionsToYaml(s))) gives s back.
template <class S>
std::string OptionsToYaml(const S& options) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  options_yaml::YamlWriter writer(out);
  const_cast<S&>(options).Visit(writer);  // Visit is shared with the reader; the writer only reads
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace dronerl
