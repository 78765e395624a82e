#include "stack.hpp"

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

StackSpec load_stack(const std::string& path, const std::map<std::string, std::string>& overrides,
                     const std::string& source_dir, const std::string& bin_dir) {
  const config::Node root = config::Node::load_file(path);
  StackSpec s;
  s.name = root.text("name");
  s.description = root.text("description", "");
  s.stop_timeout_s = root.number("stop_timeout_s", 0.1, 600.0, 10.0, "s");
  const config::Node vars = root.child_or_empty("vars");
  for (const auto& k : vars.keys()) s.vars[k] = vars.text(k);
  for (const auto& [k, v] : overrides) {
    if (!s.vars.count(k))
      throw config::ConfigError(path + ": --set " + k + "=...: the stack has no variable '" + k +
                                "' (it declares: " + [&] {
                                  std::string l;
                                  for (const auto& kv : s.vars) l += (l.empty() ? "" : ", ") + kv.first;
                                  return l.empty() ? std::string("none") : l;
                                }() + ")");
    s.vars[k] = v;
  }
  s.vars["source"] = source_dir;
  s.vars["bin"] = bin_dir;
  // A variable's value may use ${source} and ${bin} (one level, no cycles).
  const std::map<std::string, std::string> builtins{{"source", source_dir}, {"bin", bin_dir}};
  for (auto& [k, v] : s.vars) {
    try {
      v = substitute(v, builtins);
    } catch (const std::out_of_range& e) {
      throw config::ConfigError(vars.where(k) + ": " + e.what() + " (a variable may use ${source} and ${bin})");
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
    ps.start_delay_s = p.number("start_delay_s", 0.0, 600.0, 0.0, "s");
    ps.netns = sub(p, "netns", p.text("netns", ""));
    for (const auto& other : s.processes)
      if (other.name == ps.name) throw config::ConfigError(p.where("name") + ": '" + ps.name + "' appears twice");
    s.processes.push_back(ps);
  }
  if (s.processes.empty()) throw config::ConfigError(path + ": processes: the stack starts nothing");
  root.check_unknown();
  return s;
}

}  // namespace nr5g::launch
