#include "launch_spec.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <set>
#include <stdexcept>
#include <vector>

namespace agdds::launch {
namespace {

// Levenshtein distance, for "did you mean" on a misspelled key.
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// A key the loader does not read would be ignored and its default used without a word (a
// misspelled `ready_timout_s` launched with 30 s): every key of a map must be a known one.
void check_keys(const YAML::Node& n, const std::vector<std::string>& known, const std::string& where) {
  for (const auto& kv : n) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string closest;
    size_t best = std::string::npos;
    for (const std::string& k : known)
      if (const size_t d = edit_distance(key, k); d < best) best = d, closest = k;
    std::string known_list;
    for (const std::string& k : known) known_list += (known_list.empty() ? "" : ", ") + k;
    // Only a near miss is suggested; otherwise the list of keys says more.
    const bool near = best <= std::max<size_t>(2, key.size() / 3);
    throw std::runtime_error(where + ": unknown key '" + key + "'" + (near ? " (did you mean '" + closest + "'?)" : "") +
                             "; the keys here are: " + known_list);
  }
}

ProcessSpec parse_process(const YAML::Node& n, const std::string& where) {
  ProcessSpec p;
  if (!n.IsMap()) throw std::runtime_error(where + ": expected a map");
  check_keys(n, {"name", "executable", "args", "ready_timeout_s", "restart", "max_restarts", "restart_delay_s", "identity"},
             where);
  if (!n["executable"]) throw std::runtime_error(where + ": 'executable' is required");
  p.executable = n["executable"].as<std::string>();
  p.name = n["name"] ? n["name"].as<std::string>() : p.executable;
  if (n["args"]) {
    if (!n["args"].IsSequence()) throw std::runtime_error(where + ": 'args' must be a list");
    for (const auto& a : n["args"]) p.args.push_back(a.as<std::string>());
  }
  if (n["ready_timeout_s"]) p.ready_timeout_s = n["ready_timeout_s"].as<double>();
  p.identity = n["identity"] ? n["identity"].as<std::string>() : p.name;
  if (p.identity.empty() || p.identity.find('/') != std::string::npos || p.identity.find("..") != std::string::npos)
    throw std::runtime_error(where + ": identity must be a plain name, not '" + p.identity + "'");
  if (n["restart"]) {
    const std::string r = n["restart"].as<std::string>();
    if (r != "never" && r != "on-failure")
      throw std::runtime_error(where + ": restart must be 'never' or 'on-failure', not '" + r + "'");
    p.restart = r == "on-failure" ? ProcessSpec::Restart::kOnFailure : ProcessSpec::Restart::kNever;
  }
  if (n["max_restarts"]) p.max_restarts = n["max_restarts"].as<int>();
  if (n["restart_delay_s"]) p.restart_delay_s = n["restart_delay_s"].as<double>();
  if (p.max_restarts < 0 || p.max_restarts > 1000) throw std::runtime_error(where + ": max_restarts must be in 0..1000");
  if (!(p.restart_delay_s >= 0 && p.restart_delay_s <= 600))
    throw std::runtime_error(where + ": restart_delay_s must be in 0..600 s");
  return p;
}
}  // namespace

LaunchSpec load_launch_spec(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot read launch spec " + path + ": " + e.what());
  }
  LaunchSpec spec;
  try {
    if (!root.IsMap()) throw std::runtime_error(path + ": expected a map with name, services and job");
    check_keys(root, {"name", "services", "job"}, path);
    spec.name = root["name"] ? root["name"].as<std::string>() : path;
    std::set<std::string> names;
    if (root["services"]) {
      if (!root["services"].IsSequence()) throw std::runtime_error(path + ": 'services' must be a list");
      int i = 0;
      for (const auto& s : root["services"]) {
        // The service's name (when it has one) says where, not only its index.
        std::string where = path + ": services[" + std::to_string(i++) + "]";
        if (s.IsMap() && s["name"] && s["name"].IsScalar()) where += " (" + s["name"].as<std::string>() + ")";
        else if (s.IsMap() && s["executable"] && s["executable"].IsScalar()) where += " (" + s["executable"].as<std::string>() + ")";
        spec.services.push_back(parse_process(s, where));
        if (!names.insert(spec.services.back().name).second)
          throw std::runtime_error(path + ": service '" + spec.services.back().name + "' listed twice");
      }
    }
    if (root["job"]) {
      spec.has_job = true;
      spec.job = parse_process(root["job"], path + ": job");
      if (!root["job"]["identity"]) spec.job.identity = "orchestrator";
      if (root["job"]["restart"] || root["job"]["max_restarts"] || root["job"]["restart_delay_s"])
        throw std::runtime_error(path + ": job: restart, max_restarts and restart_delay_s are for services (the job runs once)");
    }
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  if (spec.services.empty() && !spec.has_job) throw std::runtime_error(path + ": no services and no job");
  return spec;
}

std::string expand(const std::string& arg, const std::vector<std::pair<std::string, std::string>>& vars) {
  std::string out;
  size_t i = 0;
  while (i < arg.size()) {
    const size_t start = arg.find("${", i);
    if (start == std::string::npos) {
      out += arg.substr(i);
      break;
    }
    const size_t end = arg.find('}', start);
    if (end == std::string::npos) throw std::runtime_error("unterminated ${ in '" + arg + "'");
    out += arg.substr(i, start - i);
    const std::string name = arg.substr(start + 2, end - start - 2);
    bool found = false;
    for (const auto& [k, v] : vars)
      if (k == name) {
        out += v;
        found = true;
      }
    if (!found) throw std::runtime_error("unknown variable ${" + name + "} in '" + arg + "'");
    i = end + 1;
  }
  return out;
}

}  // namespace agdds::launch
