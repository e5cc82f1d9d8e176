#include "idl/dds_config.h"

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace canyon {

namespace fs = std::filesystem;

namespace {

constexpr const char* kUriVariable = "CYCLONEDDS_URI";
constexpr const char* kOverrideVariable = "CANYON_DDS_CONFIG";
constexpr const char* kFileName = "cyclonedds-loopback.xml";

bool isFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

std::string absolutePath(const fs::path& p) {
  std::error_code ec;
  const fs::path canonical = fs::canonical(p, ec);
  return ec ? fs::absolute(p).string() : canonical.string();
}

fs::path executableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

}  // namespace

std::string bundledDdsConfigPath() {
  if (const char* override_path = std::getenv(kOverrideVariable); override_path && *override_path) {
    if (!isFile(override_path)) {
      throw std::runtime_error(std::string("DDS config: ") + kOverrideVariable + "=" + override_path +
                               " is not a readable file");
    }
    return absolutePath(override_path);
  }
  std::vector<fs::path> candidates;
  if (const fs::path dir = executableDir(); !dir.empty()) {
    candidates.push_back(dir / ".." / CANYON_DDS_CONFIG_INSTALL_SUFFIX);
    candidates.push_back(dir / kFileName);
  }
  candidates.emplace_back(CANYON_DDS_CONFIG_SOURCE_PATH);
  std::string tried;
  for (const fs::path& candidate : candidates) {
    if (isFile(candidate)) return absolutePath(candidate);
    tried += (tried.empty() ? "" : ", ") + candidate.string();
  }
  throw std::runtime_error("DDS config: bundled loopback config not found (tried " + tried +
                           "); set CYCLONEDDS_URI or " + kOverrideVariable);
}

std::string ensureDdsConfig() {
  // Serialised so two threads starting up cannot both set the variable; see the header for why
  // this still has to happen before other threads use the environment.
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  if (const char* uri = std::getenv(kUriVariable); uri && *uri) {
    return std::string("DDS: using ") + kUriVariable + "=" + uri;
  }
  const std::string path = bundledDdsConfigPath();
  const std::string uri = "file://" + path;
  if (setenv(kUriVariable, uri.c_str(), 1) != 0) {
    throw std::runtime_error(std::string("DDS config: setenv(") + kUriVariable + ") failed");
  }
  return std::string("DDS: ") + kUriVariable + " unset, using bundled loopback-only config " + path;
}

}  // namespace canyon
