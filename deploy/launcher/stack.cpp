#include "stack.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "nr5g/common/config.hpp"

namespace nr5g::launch {

std::string substitute(const std::string& text, const std::map<std::string, std::string>& vars) {
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    const std::size_t open = text.find("${", i);
    if (open == std::string::npos) {
      out += text.substr(i);
      break;
    }
    const std::size_t close = text.find('}', open);
    if (close == std::string::npos) throw std::out_of_range("unterminated ${ in '" + text + "'");
    out += text.substr(i, open - i);
    const std::string name = text.substr(open + 2, close - open - 2);
    const auto it = vars.find(name);
    if (it == vars.end()) throw std::out_of_range("unknown variable ${" + name + "} in '" + text + "'");
    out += it->second;
    i = close + 1;
  }
  return out;
}

namespace {

/// A substituted value that must be a boolean (`enabled: "${with_x}"`).
bool parse_bool(const config::Node& n, const std::string& key, const std::string& v) {
  if (v == "true" || v == "yes" || v == "1") return true;
  if (v == "false" || v == "no" || v == "0") return false;
  throw config::ConfigError(n.where(key) + ": '" + v + "' is not a boolean (true or false)");
}

/// A substituted value that must be an integer in [lo, hi] (`port: "${ds_port}"`).
int parse_int(const config::Node& n, const std::string& key, const std::string& v, int lo, int hi) {
  std::size_t used = 0;
  long x = 0;
  try {
    x = std::stol(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != v.size() || x < lo || x > hi)
    throw config::ConfigError(n.where(key) + ": '" + v + "' is not an integer in [" + std::to_string(lo) + ", " +
                              std::to_string(hi) + "]");
  return static_cast<int>(x);
}

}  // namespace

StackSpec load_stack(const std::string& path, const std::map<std::string, std::string>& overrides,
                     const std::string& source_dir, const std::string& bin_dir, const std::string& run_dir) {
  const config::Node root = config::Node::load_file(path);
  StackSpec s;
  s.name = root.text("name");
  s.description = root.text("description", "");
  s.stop_timeout_s = root.number("stop_timeout_s", 0.1, 600.0, 10.0, "s");
  const config::Node vars = root.child_or_empty("vars");
  for (const auto& k : vars.keys()) s.vars[k] = vars.text(k);
  for (const auto& [k, v] : overrides) {
    if (!s.vars.count(k))
      throw config::ConfigError(path + ": --set " + k + "=...: the stack has no variable '" + k + "' (it declares: " +
                                [&] {
                                  std::string l;
                                  for (const auto& kv : s.vars) l += (l.empty() ? "" : ", ") + kv.first;
                                  return l.empty() ? std::string("none") : l;
                                }() +
                                ")");
    s.vars[k] = v;
  }
  s.vars["source"] = source_dir;
  s.vars["bin"] = bin_dir;
  s.vars["run_dir"] = run_dir;
  // A variable's value may use ${source}, ${bin} and ${run_dir} (one level, no cycles).
  const std::map<std::string, std::string> builtins{{"source", source_dir}, {"bin", bin_dir}, {"run_dir", run_dir}};
  for (auto& [k, v] : s.vars) {
    try {
      v = substitute(v, builtins);
    } catch (const std::out_of_range& e) {
      throw config::ConfigError(vars.where(k) + ": " + e.what() +
                                " (a variable may use ${source}, ${bin} and ${run_dir})");
    }
  }
  auto sub = [&](const config::Node& n, const std::string& key, const std::string& v) {
    try {
      return substitute(v, s.vars);
    } catch (const std::out_of_range& e) {
      throw config::ConfigError(n.where(key) + ": " + e.what());
    }
  };
  const config::Node env = root.child_or_empty("env");
  for (const auto& k : env.keys()) s.env[k] = sub(env, k, env.text(k));
  if (root.has("files"))
    for (const config::Node& f : root.list("files")) {
      FileSpec fs;
      fs.template_path = sub(f, "template", f.text("template"));
      fs.output = sub(f, "output", f.text("output"));
      s.files.push_back(fs);
    }
  if (root.has("discovery_server")) {
    const config::Node ds = root.child("discovery_server");
    auto& d = s.discovery_server;
    d.enabled = parse_bool(ds, "enabled", sub(ds, "enabled", ds.text("enabled", "true")));
    d.id = parse_int(ds, "id", sub(ds, "id", ds.text("id", "0")), 0, 255);
    d.address = sub(ds, "address", ds.text("address", ""));
    d.port = parse_int(ds, "port", sub(ds, "port", ds.text("port", "11811")), 1, 65535);
    d.xml = sub(ds, "xml", ds.text("xml", ""));
    d.profile = sub(ds, "profile", ds.text("profile", d.profile));
    d.netns = sub(ds, "netns", ds.text("netns", ""));
    if (d.address.empty() && d.xml.empty())
      throw config::ConfigError(ds.where("address") + ": give the address to listen on, or xml: a profile file");
  }
  std::vector<std::string> names;
  for (const config::Node& p : root.list("processes")) {
    ProcessSpec ps;
    ps.name = p.text("name");
    for (const auto& arg : p.texts("command")) ps.command.push_back(sub(p, "command", arg));
    if (ps.command.empty()) throw config::ConfigError(p.where("command") + ": must not be empty");
    const config::Node penv = p.child_or_empty("env");
    for (const auto& k : penv.keys()) ps.env[k] = sub(penv, k, penv.text(k));
    ps.ends_stack = p.flag("ends_stack", false);
    ps.restart = p.choice("restart", {"never", "on-failure"}, "never");
    ps.max_restarts = static_cast<int>(p.integer("max_restarts", 0, 100, 3));
    ps.stop_timeout_s = p.number("stop_timeout_s", 0.1, 3600.0, -1.0, "s");
    ps.start_delay_s = p.number("start_delay_s", 0.0, 600.0, 0.0, "s");
    ps.netns = sub(p, "netns", p.text("netns", ""));
    const bool enabled = parse_bool(p, "enabled", sub(p, "enabled", p.text("enabled", "true")));
    for (const auto& other : names)
      if (other == ps.name) throw config::ConfigError(p.where("name") + ": '" + ps.name + "' appears twice");
    if (ps.name == "discovery_server")
      throw config::ConfigError(p.where("name") + ": 'discovery_server' is reserved (use the discovery_server: key)");
    names.push_back(ps.name);
    if (enabled) s.processes.push_back(ps);
  }
  if (s.processes.empty()) throw config::ConfigError(path + ": processes: the stack starts nothing");
  root.check_unknown();
  return s;
}

void render_files(const StackSpec& stack) {
  for (const auto& f : stack.files) {
    std::ifstream in(f.template_path);
    if (!in) throw config::ConfigError("files: cannot read template " + f.template_path);
    std::stringstream text;
    text << in.rdbuf();
    std::string rendered;
    try {
      rendered = substitute(text.str(), stack.vars);
    } catch (const std::out_of_range& e) {
      throw config::ConfigError("files: template " + f.template_path + ": " + e.what() +
                                " (declare it under vars: or pass --set NAME=VALUE)");
    }
    const std::filesystem::path out(f.output);
    if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
    // Write a sibling and rename: a process never reads a half-written file.
    const std::string tmp = f.output + ".tmp";
    {
      std::ofstream o(tmp, std::ios::trunc);
      o << rendered;
      if (!o) throw config::ConfigError("files: cannot write " + tmp);
    }
    std::filesystem::rename(tmp, out);
  }
}

ProcessSpec discovery_server_process(const DiscoveryServerSpec& ds) {
  ProcessSpec p;
  p.name = "discovery_server";
  if (!ds.xml.empty())
    p.command = {"fastdds", "discovery", "-x", ds.profile + "@" + ds.xml};
  else
    p.command = {"fastdds", "discovery", "-i", std::to_string(ds.id), "-l", ds.address, "-p", std::to_string(ds.port)};
  p.netns = ds.netns;
  p.restart = "on-failure";  // clients reconnect to a restarted server
  p.stop_last = true;
  return p;
}

}  // namespace nr5g::launch
