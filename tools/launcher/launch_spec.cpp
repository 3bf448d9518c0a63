#include "launch_spec.hpp"

#include <yaml-cpp/yaml.h>

#include <set>
#include <stdexcept>

namespace agdds::launch {
namespace {
ProcessSpec parse_process(const YAML::Node& n, const std::string& where) {
  ProcessSpec p;
  if (!n.IsMap()) throw std::runtime_error(where + ": expected a map");
  if (!n["executable"]) throw std::runtime_error(where + ": 'executable' is required");
  p.executable = n["executable"].as<std::string>();
  p.name = n["name"] ? n["name"].as<std::string>() : p.executable;
  if (n["args"]) {
    if (!n["args"].IsSequence()) throw std::runtime_error(where + ": 'args' must be a list");
    for (const auto& a : n["args"]) p.args.push_back(a.as<std::string>());
  }
  if (n["ready_timeout_s"]) p.ready_timeout_s = n["ready_timeout_s"].as<double>();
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
    spec.name = root["name"] ? root["name"].as<std::string>() : path;
    std::set<std::string> names;
    if (root["services"]) {
      int i = 0;
      for (const auto& s : root["services"]) {
        spec.services.push_back(parse_process(s, path + ": services[" + std::to_string(i++) + "]"));
        if (!names.insert(spec.services.back().name).second)
          throw std::runtime_error(path + ": service '" + spec.services.back().name + "' listed twice");
      }
    }
    if (root["job"]) {
      spec.has_job = true;
      spec.job = parse_process(root["job"], path + ": job");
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
