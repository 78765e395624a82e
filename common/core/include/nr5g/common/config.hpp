// Typed, validated configuration from YAML.
//
// Every value is read through a Node accessor that states its type and its
// allowed range; a missing key, a wrong type or an out-of-range value throws
// ConfigError with a message that names the file, the full key path and what
// is allowed. Keys present in the file but never read are reported by
// check_unknown(), so a typo does not silently fall back to a default.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

// yaml-cpp stays out of this header (it is included by nearly every TU):
// the YAML::Node is held behind a pointer; config.cpp and the few parsers
// that look at raw YAML include <yaml-cpp/yaml.h> themselves.
namespace YAML {
class Node;
}  // namespace YAML

namespace nr5g::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One key a parser read, for the generated key reference
/// (docs/configuration-keys.md, nr5g_config_keys).
struct KeyUse {
  std::string type;     ///< number, integer, flag, text, choice, numbers, texts, map, list
  std::string allowed;  ///< range or choices, as the error messages state them
  std::string unit;
  std::string fallback;  ///< the default when absent; empty: required
  bool required = false;
};
/// While set (non-null), every accessor records the key it reads under its
/// path with list indices as [] (e.g. cells[].position_m). Tools only: not
/// thread safe.
void record_keys(std::map<std::string, KeyUse>* into);

class Node {
 public:
  /// An empty map from no file (e.g. a default-constructed Scenario's root).
  Node();
  /// Loads a YAML file; throws ConfigError naming the file on I/O or syntax errors.
  static Node load_file(const std::string& path);
  /// Parses YAML text; `source` names it in error messages.
  static Node from_string(const std::string& yaml, const std::string& source = "<string>");

  /// Deep-merges `overlay` onto a copy of this node (maps merge key by key,
  /// everything else is replaced). Used for profile overrides in scenarios.
  Node merged_with(const Node& overlay) const;
  /// This file's keys over `base` (merged as merged_with); messages name
  /// this file and the base it stands on.
  Node layered_over(const Node& base) const;

  bool has(const std::string& key) const;
  /// A required map-valued child.
  Node child(const std::string& key) const;
  /// A child map, or an empty map when the key is absent.
  Node child_or_empty(const std::string& key) const;
  /// A required sequence of maps.
  std::vector<Node> list(const std::string& key) const;
  /// Keys of this map, in file order.
  std::vector<std::string> keys() const;

  double number(const std::string& key, double lo, double hi, const char* unit = "") const;
  double number(const std::string& key, double lo, double hi, double fallback, const char* unit = "") const;
  int64_t integer(const std::string& key, int64_t lo, int64_t hi) const;
  int64_t integer(const std::string& key, int64_t lo, int64_t hi, int64_t fallback) const;
  bool flag(const std::string& key) const;
  bool flag(const std::string& key, bool fallback) const;
  std::string text(const std::string& key) const;
  std::string text(const std::string& key, const std::string& fallback) const;
  std::string choice(const std::string& key, std::initializer_list<const char*> allowed) const;
  std::string choice(const std::string& key, std::initializer_list<const char*> allowed,
                     const std::string& fallback) const;
  /// choice() read straight into an enum: `options` pairs each allowed text
  /// with its value. Absent, the key takes `fallback` - pass the struct's
  /// member (`c.x = n.pick("x", {{"a", X::A}, {"b", X::B}}, c.x)`) so that
  /// the default lives in the struct's initialiser alone.
  template <typename E>
  E pick(const std::string& key, std::initializer_list<std::pair<const char*, E>> options, E fallback) const;
  /// A fixed-length list of numbers, each in [lo, hi] (size 0: any length >= 1).
  std::vector<double> numbers(const std::string& key, std::size_t size, double lo, double hi,
                              const char* unit = "") const;
  std::vector<std::string> texts(const std::string& key) const;

  /// Throws ConfigError listing keys of this map (and of every child map or
  /// list of maps that was read) that were never read.
  void check_unknown() const;
  /// Marks a key as known without reading it (sections owned by other processes).
  void ignore(const std::string& key) const;

  /// "file: path.to.key" - for messages about values this node holds.
  std::string where(const std::string& key) const;
  const std::string& path() const { return path_; }
  /// The raw YAML (include <yaml-cpp/yaml.h> to use it).
  const YAML::Node& yaml() const { return *node_; }

 private:
  Node(YAML::Node node, std::shared_ptr<const std::string> source, std::string path);
  YAML::Node get_required(const std::string& key) const;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  std::string full(const std::string& key) const;
  void note(const std::string& key, const char* type, std::string allowed, const char* unit,
            const std::string* fallback) const;
  /// Both choice() forms and pick(); `fallback` null: required.
  std::string choice_in(const std::string& key, const std::vector<const char*>& allowed,
                        const std::string* fallback) const;

  std::shared_ptr<const YAML::Node> node_;  ///< never null; immutable like every accessor
  std::shared_ptr<const std::string> source_;
  std::string path_;
  // Keys read from this map and children handed out (for check_unknown).
  std::shared_ptr<std::set<std::string>> used_;
  std::shared_ptr<std::vector<Node>> children_;
};

template <typename E>
E Node::pick(const std::string& key, std::initializer_list<std::pair<const char*, E>> options, E fallback) const {
  std::vector<const char*> names;
  const char* fallback_name = nullptr;
  for (const auto& [name, value] : options) {
    names.push_back(name);
    if (!fallback_name && value == fallback) fallback_name = name;
  }
  if (!fallback_name) throw std::logic_error(full(key) + ": the default is not one of the parser's choices");
  const std::string fallback_text = fallback_name;
  const std::string v = choice_in(key, names, &fallback_text);
  for (const auto& [name, value] : options)
    if (v == name) return value;
  return fallback;  // not reached: choice_in returns one of the names
}

}  // namespace nr5g::config
