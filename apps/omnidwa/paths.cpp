#include "paths.hpp"

#include <cstdlib>
#include <system_error>

namespace omnidwa::cli {

std::filesystem::path default_scenario_path() {
  namespace fs = std::filesystem;
  if (const char* d = std::getenv("OMNIDWA_SCENARIO_DIR"); d && *d) return fs::path(d) / "default.yaml";
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "omnidwa" / "scenarios" / "default.yaml";
    if (fs::exists(installed)) return installed;
  }
  return fs::path(OMNIDWA_SOURCE_DIR) / "scenarios" / "default.yaml";
}

}  // namespace omnidwa::cli
