#include "nr5g/common/config.hpp"

#include <cmath>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace nr5g::config {
namespace {

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "null";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  return "a map";
}

std::string fmt_num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

YAML::Node deep_merge(const YAML::Node& base, const YAML::Node& over) {
  if (!over.IsDefined() || over.IsNull()) return YAML::Clone(base);
  if (!base.IsMap() || !over.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : over) {
    const std::string k = kv.first.as<std::string>();
    out[k] = out[k] ? deep_merge(out[k], kv.second) : YAML::Clone(kv.second);
  }
  return out;
}

std::map<std::string, KeyUse>* g_keys = nullptr;

std::string range_text(double lo, double hi) { return "[" + fmt_num(lo) + ", " + fmt_num(hi) + "]"; }

}  // namespace

void record_keys(std::map<std::string, KeyUse>* into) { g_keys = into; }

void Node::note(const std::string& key, const char* type, std::string allowed, const char* unit,
                const std::string* fallback) const {
  if (!g_keys) return;
  // cells[3].id -> cells[].id
  const std::string p = full(key);
  std::string path;
  for (std::size_t i = 0; i < p.size(); ++i) {
    path += p[i];
    if (p[i] == '[')
      while (i + 1 < p.size() && p[i + 1] >= '0' && p[i + 1] <= '9') ++i;
  }
  KeyUse u{type, std::move(allowed), unit ? unit : "", fallback ? *fallback : "", fallback == nullptr};
  g_keys->emplace(path, std::move(u));  // the first reading names it (a default before a required read)
}

Node::Node(YAML::Node node, std::shared_ptr<const std::string> source, std::string path)
    : node_(std::make_shared<const YAML::Node>(std::move(node))),
      source_(std::move(source)),
      path_(std::move(path)),
      used_(std::make_shared<std::set<std::string>>()),
      children_(std::make_shared<std::vector<Node>>()) {}

Node::Node() : Node(YAML::Node(YAML::NodeType::Map), std::make_shared<const std::string>("<empty>"), "") {}

Node Node::load_file(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open the file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": invalid YAML: " + e.what());
  }
  if (!root.IsMap()) throw ConfigError(path + ": the top level must be a map of keys");
  return Node(root, std::make_shared<const std::string>(path), "");
}

Node Node::from_string(const std::string& yaml, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": invalid YAML: " + e.what());
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError(source + ": the top level must be a map of keys");
  return Node(root, std::make_shared<const std::string>(source), "");
}

Node Node::merged_with(const Node& overlay) const { return Node(deep_merge(*node_, *overlay.node_), source_, path_); }

Node Node::layered_over(const Node& base) const {
  return Node(deep_merge(*base.node_, *node_),
              std::make_shared<const std::string>(*source_ + " (over " + *base.source_ + ")"), path_);
}

std::string Node::full(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

std::string Node::where(const std::string& key) const { return *source_ + ": " + full(key); }

void Node::fail(const std::string& key, const std::string& what) const { throw ConfigError(where(key) + ": " + what); }

bool Node::has(const std::string& key) const {
  return node_->IsMap() && (*node_)[key].IsDefined() && !(*node_)[key].IsNull();
}

void Node::ignore(const std::string& key) const { used_->insert(key); }

YAML::Node Node::get_required(const std::string& key) const {
  used_->insert(key);
  if (!has(key)) fail(key, "required key is missing");
  return (*node_)[key];
}

Node Node::child(const std::string& key) const {
  YAML::Node n = get_required(key);
  if (!n.IsMap()) fail(key, "must be a map of keys, got " + describe(n));
  Node c(n, source_, full(key));
  children_->push_back(c);
  return c;
}

Node Node::child_or_empty(const std::string& key) const {
  if (!has(key)) {
    used_->insert(key);
    return Node(YAML::Node(YAML::NodeType::Map), source_, full(key));
  }
  return child(key);
}

std::vector<Node> Node::list(const std::string& key) const {
  YAML::Node n = get_required(key);
  if (!n.IsSequence()) fail(key, "must be a list, got " + describe(n));
  std::vector<Node> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = full(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) throw ConfigError(*source_ + ": " + p + ": must be a map of keys");
    Node c(n[i], source_, p);
    children_->push_back(c);
    out.push_back(c);
  }
  return out;
}

std::vector<std::string> Node::keys() const {
  std::vector<std::string> out;
  if (!node_->IsMap()) return out;
  for (const auto& kv : *node_) out.push_back(kv.first.as<std::string>());
  return out;
}

double Node::number(const std::string& key, double lo, double hi, const char* unit) const {
  note(key, "number", range_text(lo, hi), unit, nullptr);
  YAML::Node n = get_required(key);
  double v = 0.0;
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "must be a number, got " + describe(n));
  }
  const std::string u = (unit && *unit) ? std::string(" ") + unit : std::string();
  if (!std::isfinite(v) || v < lo || v > hi)
    fail(key, "= " + fmt_num(v) + u + " is out of range: allowed [" + fmt_num(lo) + ", " + fmt_num(hi) + "]" + u);
  return v;
}

double Node::number(const std::string& key, double lo, double hi, double fallback, const char* unit) const {
  const std::string d = fmt_num(fallback);
  note(key, "number", range_text(lo, hi), unit, &d);
  if (!has(key)) {
    used_->insert(key);
    return fallback;
  }
  return number(key, lo, hi, unit);
}

int64_t Node::integer(const std::string& key, int64_t lo, int64_t hi) const {
  note(key, "integer", "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]", "", nullptr);
  YAML::Node n = get_required(key);
  int64_t v = 0;
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
    v = n.as<int64_t>();
  } catch (const YAML::Exception&) {
    fail(key, "must be an integer, got " + describe(n));
  }
  if (v < lo || v > hi)
    fail(key, "= " + std::to_string(v) + " is out of range: allowed [" + std::to_string(lo) + ", " +
                  std::to_string(hi) + "]");
  return v;
}

int64_t Node::integer(const std::string& key, int64_t lo, int64_t hi, int64_t fallback) const {
  const std::string d = std::to_string(fallback);
  note(key, "integer", "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]", "", &d);
  if (!has(key)) {
    used_->insert(key);
    return fallback;
  }
  return integer(key, lo, hi);
}

bool Node::flag(const std::string& key) const {
  note(key, "flag", "true, false", "", nullptr);
  YAML::Node n = get_required(key);
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "must be true or false, got " + describe(n));
  }
}

bool Node::flag(const std::string& key, bool fallback) const {
  const std::string d = fallback ? "true" : "false";
  note(key, "flag", "true, false", "", &d);
  if (!has(key)) {
    used_->insert(key);
    return fallback;
  }
  return flag(key);
}

std::string Node::text(const std::string& key) const {
  note(key, "text", "", "", nullptr);
  YAML::Node n = get_required(key);
  if (!n.IsScalar()) fail(key, "must be a string, got " + describe(n));
  return n.Scalar();
}

std::string Node::text(const std::string& key, const std::string& fallback) const {
  note(key, "text", "", "", &fallback);
  if (!has(key)) {
    used_->insert(key);
    return fallback;
  }
  return text(key);
}

std::string Node::choice_in(const std::string& key, const std::vector<const char*>& allowed,
                            const std::string* fallback) const {
  std::string all;
  for (const char* a : allowed) all += (all.empty() ? "" : ", ") + std::string(a);
  note(key, "choice", all, "", fallback);
  if (fallback && !has(key)) {
    used_->insert(key);
    return *fallback;
  }
  const std::string v = text(key);
  for (const char* a : allowed)
    if (v == a) return v;
  fail(key, "= '" + v + "' is not allowed: choose one of {" + all + "}");
}

std::string Node::choice(const std::string& key, std::initializer_list<const char*> allowed) const {
  return choice_in(key, std::vector<const char*>(allowed), nullptr);
}

std::string Node::choice(const std::string& key, std::initializer_list<const char*> allowed,
                         const std::string& fallback) const {
  return choice_in(key, std::vector<const char*>(allowed), &fallback);
}

std::vector<double> Node::numbers(const std::string& key, std::size_t size, double lo, double hi,
                                  const char* unit) const {
  note(key, size ? ("numbers[" + std::to_string(size) + "]").c_str() : "numbers", range_text(lo, hi), unit, nullptr);
  YAML::Node n = get_required(key);
  if (!n.IsSequence()) fail(key, "must be a list of numbers, got " + describe(n));
  if (size != 0 && n.size() != size)
    fail(key, "must have exactly " + std::to_string(size) + " numbers, got " + std::to_string(n.size()));
  if (n.size() == 0) fail(key, "must not be empty");
  std::vector<double> out;
  const std::string u = (unit && *unit) ? std::string(" ") + unit : std::string();
  for (std::size_t i = 0; i < n.size(); ++i) {
    double v = 0.0;
    try {
      v = n[i].as<double>();
    } catch (const YAML::Exception&) {
      fail(key + "[" + std::to_string(i) + "]", "must be a number, got " + describe(n[i]));
    }
    if (!std::isfinite(v) || v < lo || v > hi)
      fail(key + "[" + std::to_string(i) + "]",
           "= " + fmt_num(v) + u + " is out of range: allowed [" + fmt_num(lo) + ", " + fmt_num(hi) + "]" + u);
    out.push_back(v);
  }
  return out;
}

std::vector<std::string> Node::texts(const std::string& key) const {
  note(key, "texts", "", "", nullptr);
  YAML::Node n = get_required(key);
  if (!n.IsSequence()) fail(key, "must be a list of strings, got " + describe(n));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) fail(key + "[" + std::to_string(i) + "]", "must be a string, got " + describe(n[i]));
    out.push_back(n[i].Scalar());
  }
  return out;
}

void Node::check_unknown() const {
  std::string unknown;
  for (const std::string& k : keys())
    if (!used_->count(k)) unknown += (unknown.empty() ? "" : ", ") + full(k);
  if (!unknown.empty())
    throw ConfigError(*source_ + ": unknown key(s): " + unknown + " (misspelt? see docs/configuration.md)");
  for (const Node& c : *children_) c.check_unknown();
}

}  // namespace nr5g::config
