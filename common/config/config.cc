// YAML reading and writing for Config, driven by each section's Visit().
#include "common/config/config.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <set>
#include <sstream>

namespace dronerl {
namespace {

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

std::string Describe(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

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

  void RejectUnknownKeys() const {
    if (!node_ || !node_.IsMap()) return;
    for (const auto& kv : node_) {
      const std::string k = kv.first.as<std::string>();
      if (!used_.count(k)) throw ConfigError(prefix_ + k, Describe(kv.second), "unknown key");
    }
  }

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

// Writes every field into a YAML map, in declaration order.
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

// "a.b.c=value" -> sets root[a][b][c] = value (parsed as YAML, so lists work too).
void ApplyOverride(YAML::Node& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set " + assignment + ": expected key=value, e.g. a2c.gamma=0.99");
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception&) {
    value = YAML::Node(text);
  }
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) throw ConfigError("--set " + assignment + ": empty key segment");
    parts.push_back(part);
  }
  // yaml-cpp nodes are handles: walk by reassigning, then set the leaf.
  std::vector<YAML::Node> chain{root};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (!next || next.IsNull()) {
      chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = chain.back()[parts[i]];
    }
    chain.push_back(next);
  }
  chain.back()[parts.back()] = value;
}

Config Parse(YAML::Node root, const std::string& source,
             const std::vector<std::string>& overrides) {
  Config config;
  std::string where = source;
  try {
    if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    for (const auto& o : overrides) ApplyOverride(root, o);
    if (!overrides.empty()) where = source + " (with --set)";
    YamlReader reader(root, "");
    config.Visit(reader);
    reader.RejectUnknownKeys();
  } catch (const ConfigError& e) {
    throw ConfigError(where + ": " + e.what());
  } catch (const YAML::Exception& e) {
    throw ConfigError(where + ": " + e.what());
  }
  return config;
}

}  // namespace

Config LoadConfig(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open config file");
  YAML::Node root;
  try {
    root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": not valid YAML: " + e.what());
  }
  return Parse(root, path, overrides);
}

Config ParseConfig(const std::string& yaml_text, const std::string& source,
                   const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": not valid YAML: " + e.what());
  }
  return Parse(root, source, overrides);
}

std::string ConfigToYaml(const Config& config) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  YamlWriter writer(out);
  const_cast<Config&>(config).Visit(writer);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace dronerl
