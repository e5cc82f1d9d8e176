#include "server/server_options.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "solver/window.h"

namespace canyon {
namespace {

// The keys of one YAML map, read one by one; a key nobody asked for is an error at the end.
class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string prefix, const std::string& source)
      : node_(node), prefix_(std::move(prefix)), source_(source) {
    if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) fail("", "must be a map");
  }
  void finish() const {
    if (!node_.IsMap()) return;
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      if (!asked_.count(key)) fail(key, "unknown key");
    }
  }
  YAML::Node get(const std::string& key) {
    asked_.insert(key);
    if (!node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    // A const lookup of a missing key yields an invalid node that throws on use: hand out a
    // valid, undefined one instead.
    const YAML::Node v = static_cast<const YAML::Node&>(node_)[key];
    return v.IsDefined() ? v : YAML::Node(YAML::NodeType::Undefined);
  }
  template <class T>
  bool read(const std::string& key, T& out, const char* expected) {
    const YAML::Node v = get(key);
    if (!v.IsDefined() || v.IsNull()) return false;
    try {
      out = v.as<T>();
    } catch (const YAML::Exception&) {
      fail(key, std::string("must be ") + expected);
    }
    return true;
  }
  void positive(const std::string& key, double& out) {
    if (read(key, out, "a number") && !(std::isfinite(out) && out > 0)) fail(key, "must be a positive number");
  }
  void count(const std::string& key, std::size_t& out, std::size_t minimum) {
    long long v = 0;
    if (!read(key, v, "an integer")) return;
    if (v < static_cast<long long>(minimum)) fail(key, "must be at least " + std::to_string(minimum));
    out = static_cast<std::size_t>(v);
  }
  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    throw std::runtime_error(source_ + ": " + prefix_ + key + ": " + why);
  }

 private:
  YAML::Node node_;
  std::string prefix_;
  const std::string& source_;
  std::set<std::string> asked_;
};

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::vector<EstimatorKind> parseEstimatorList(const std::vector<std::string>& names) {
  std::vector<EstimatorKind> out;
  for (const std::string& name : names) {
    const auto kind = parseEstimatorKind(name);
    if (!kind) throw std::runtime_error("unknown estimator '" + name + "' (expected ekf-lc, ekf-tc, fgo-lc, fgo-tc)");
    for (EstimatorKind k : out)
      if (k == *kind) throw std::runtime_error("estimator '" + name + "' is listed twice");
    out.push_back(*kind);
  }
  return out;
}

EstimatorOptions loadEstimatorOptionsWithOverrides(const std::string& estimator_config,
                                                   const std::vector<std::string>& overrides) {
  return loadEstimatorConfigWithOverrides(estimator_config, overrides).estimator;
}

EstimatorConfig loadEstimatorConfigWithOverrides(const std::string& estimator_config,
                                                 const std::vector<std::string>& overrides) {
  if (overrides.empty()) return estimator_config.empty() ? EstimatorConfig{} : loadEstimatorConfig(estimator_config);
  YAML::Node root;
  const std::string source = estimator_config.empty() ? std::string("built-in estimator defaults") : estimator_config;
  try {
    root = estimator_config.empty() ? YAML::Node(YAML::NodeType::Map) : YAML::Load(readFile(estimator_config));
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(estimator_config + ": not valid YAML: " + e.what());
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  for (const std::string& item : overrides) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
      throw std::runtime_error("--set " + item + ": expected KEY=VALUE, e.g. gnss.s_uere=5");
    const std::string path = item.substr(0, eq);
    YAML::Node value;
    try {
      value = YAML::Load(item.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw std::runtime_error("--set " + item + ": value is not valid YAML: " + e.what());
    }
    // Walk (creating maps) down to the parent of the last key. yaml-cpp nodes are handles, so
    // assigning to a child updates the tree.
    std::vector<std::string> keys;
    std::stringstream ss(path);
    for (std::string k; std::getline(ss, k, '.');) {
      if (k.empty()) throw std::runtime_error("--set " + item + ": empty key in '" + path + "'");
      keys.push_back(k);
    }
    std::vector<YAML::Node> chain{root};
    for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
      YAML::Node child = chain.back()[keys[i]];
      if (!child.IsDefined() || child.IsNull()) {
        chain.back()[keys[i]] = YAML::Node(YAML::NodeType::Map);
        child = chain.back()[keys[i]];
      }
      if (!child.IsMap()) throw std::runtime_error("--set " + item + ": '" + keys[i] + "' is not a section");
      chain.push_back(child);
    }
    chain.back()[keys.back()] = value;
  }
  YAML::Emitter out;
  out << root;
  return parseEstimatorConfig(out.c_str(), source + " with --set overrides");
}

ServerOptions parseServerOptions(const std::string& yaml_text, const std::string& source,
                                 const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(source + ": not valid YAML: " + e.what());
  }
  ServerOptions o;
  MapReader top(root, "", source);
  long long domain = o.domain;
  if (top.read("domain", domain, "an integer")) {
    // Cyclone's default port mapping allows domains 0..232.
    if (domain < 0 || domain > 232) top.fail("domain", "must be in 0..232");
    o.domain = static_cast<int>(domain);
  }
  top.read("partition", o.partition, "a string");
  top.read("server_id", o.server_id, "a string");
  std::vector<std::string> names;
  if (top.read("estimators", names, "a list of estimator names")) {
    try {
      o.estimators = parseEstimatorList(names);
    } catch (const std::runtime_error& e) {
      top.fail("estimators", e.what());
    }
  }
  if (top.read("estimator_config", o.estimator_config, "a file name") && !o.estimator_config.empty()) {
    std::filesystem::path p(o.estimator_config);
    if (p.is_relative() && !base_dir.empty()) p = std::filesystem::path(base_dir) / p;
    o.estimator_config = p.lexically_normal().string();
    const EstimatorConfig config = loadEstimatorConfig(o.estimator_config);
    o.estimator = config.estimator;
    o.window = config.window;
  }
  top.count("max_vehicles", o.max_vehicles, 1);
  top.positive("status_period_s", o.status_period_s);
  top.count("latency_samples", o.latency_samples, 1);
  top.positive("shutdown_timeout_s", o.shutdown_timeout_s);
  top.positive("idle_wait_s", o.idle_wait_s);
  MapReader align(top.get("alignment"), "alignment.", source);
  align.positive("imu_hold_s", o.alignment.imu_hold_s);
  if (align.read("reorder_window_s", o.alignment.reorder_window_s, "a number") &&
      !(std::isfinite(o.alignment.reorder_window_s) && o.alignment.reorder_window_s >= 0))
    align.fail("reorder_window_s", "must be a number >= 0");
  align.count("max_pending_epochs", o.alignment.max_pending_epochs, 1);
  align.count("max_buffered_imu", o.alignment.max_buffered_imu, 1);
  align.positive("max_lead_s", o.alignment.max_lead_s);
  align.count("lead_confirmations", o.alignment.lead_confirmations, 1);
  align.finish();
  MapReader journal(top.get("journal"), "journal.", source);
  journal.read("path", o.journal.path, "a file name");
  if (!o.journal.path.empty()) {
    std::filesystem::path p(o.journal.path);
    if (p.is_relative() && !base_dir.empty()) p = std::filesystem::path(base_dir) / p;
    o.journal.path = p.lexically_normal().string();
  }
  std::string sync;
  if (journal.read("sync", sync, "normal or full")) {
    if (sync == "normal") o.journal.sync = JournalSync::Normal;
    else if (sync == "full") o.journal.sync = JournalSync::Full;
    else journal.fail("sync", "must be normal or full");
  }
  journal.positive("retention_s", o.journal.retention_s);
  journal.count("compact_batch", o.journal.compact_batch, 1);
  journal.finish();
  top.finish();
  return o;
}

ServerOptions loadServerOptions(const std::string& path) {
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return parseServerOptions(readFile(path), path, dir);
}

void ServerOptions::validate() const {
  const auto fail = [](const std::string& why) { throw std::invalid_argument("server options: " + why); };
  if (domain < 0 || domain > 232) fail("domain " + std::to_string(domain) + " is outside 0..232");
  if (estimators.empty()) fail("estimators: at least one estimator must run");
  if (server_id.size() > 64) fail("server_id is longer than the wire's 64 characters");
  if (partition.find('\0') != std::string::npos) fail("partition contains a NUL character");
  if (max_vehicles < 1) fail("max_vehicles must be at least 1");
  if (!(alignment.imu_hold_s > 0)) fail("alignment.imu_hold_s must be positive");
  if (!(alignment.reorder_window_s >= 0)) fail("alignment.reorder_window_s must be >= 0");
  if (!(alignment.max_lead_s > 0)) fail("alignment.max_lead_s must be positive");
  if (alignment.lead_confirmations < 1) fail("alignment.lead_confirmations must be at least 1");
  if (!(status_period_s > 0)) fail("status_period_s must be positive");
  if (latency_samples < 1) fail("latency_samples must be at least 1");
  if (!(shutdown_timeout_s > 0)) fail("shutdown_timeout_s must be positive");
  if (!(idle_wait_s > 0)) fail("idle_wait_s must be positive");
  if (!(journal.retention_s > 0)) fail("journal.retention_s must be positive");
  if (journal.compact_batch < 1) fail("journal.compact_batch must be at least 1");
}

}  // namespace canyon

namespace canyon {
namespace {

std::string estimatorNames(const std::vector<EstimatorKind>& kinds) {
  std::string out;
  for (EstimatorKind k : kinds) out += (out.empty() ? "" : ",") + std::string(estimatorName(k));
  return out;
}

// "30 s", or "adaptive 5-30 s" when the factor graphs start adaptive.
std::string windowLabel(const ServerOptions& o) {
  return o.window.adaptive ? adaptiveWindowLabel(o.window.adaptive_window) : o.estimator.smoother.window.label();
}

}  // namespace

std::string describeServerOptions(const ServerOptions& o) {
  std::ostringstream s;
  s << "domain: " << o.domain << "\n"
    << "partition: \"" << o.partition << "\"\n"
    << "server_id: \"" << o.server_id << "\"\n"
    << "estimators: [" << estimatorNames(o.estimators) << "]\n"
    << "estimator_config: \"" << o.estimator_config << "\"\n"
    << "  # in force: smoother.window " << windowLabel(o) << ", retention_s "
    << o.estimator.retention_s << ", gnss.s_uere " << o.estimator.gnss.s_uere << ", backend "
    << (o.estimator.smoother.backend == SmootherBackend::Incremental ? "incremental" : "reference") << "\n"
    << "max_vehicles: " << o.max_vehicles << "\n"
    << "status_period_s: " << o.status_period_s << "\n"
    << "latency_samples: " << o.latency_samples << "\n"
    << "shutdown_timeout_s: " << o.shutdown_timeout_s << "\n"
    << "idle_wait_s: " << o.idle_wait_s << "\n"
    << "alignment:\n"
    << "  imu_hold_s: " << o.alignment.imu_hold_s << "\n"
    << "  reorder_window_s: " << o.alignment.reorder_window_s << "\n"
    << "  max_pending_epochs: " << o.alignment.max_pending_epochs << "\n"
    << "  max_buffered_imu: " << o.alignment.max_buffered_imu << "\n"
    << "  max_lead_s: " << o.alignment.max_lead_s << "\n"
    << "  lead_confirmations: " << o.alignment.lead_confirmations << "\n"
    << "journal:\n"
    << "  path: \"" << o.journal.path << "\"\n"
    << "  sync: " << (o.journal.sync == JournalSync::Full ? "full" : "normal") << "\n"
    << "  retention_s: " << o.journal.retention_s << "\n"
    << "  compact_batch: " << o.journal.compact_batch << "\n";
  return s.str();
}

std::string describeServerOptionsInline(const ServerOptions& o) {
  std::ostringstream s;
  s << "estimators " << estimatorNames(o.estimators) << ", window " << windowLabel(o)
    << ", retention " << o.estimator.retention_s << " s, "
    << (o.estimator_config.empty() ? std::string("built-in estimator defaults") : "estimator config " + o.estimator_config)
    << ", max " << o.max_vehicles << " vehicles, IMU hold " << o.alignment.imu_hold_s << " s, reorder window "
    << o.alignment.reorder_window_s << " s, "
    << (o.journal.path.empty() ? std::string("no journal") : "journal " + o.journal.path);
  return s.str();
}

}  // namespace canyon
