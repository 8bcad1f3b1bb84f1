#include "tool_paths.hpp"

#include <cstdlib>
#include <string>
#include <system_error>

namespace omnidwa::cli {

std::filesystem::path tool_script_path(std::string_view name) {
  namespace fs = std::filesystem;
  if (const char* d = std::getenv("OMNIDWA_TOOLS_DIR"); d && *d) return fs::path(d) / std::string(name);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "omnidwa" / "tools" / std::string(name);
    if (fs::exists(installed)) return installed;
  }
  return fs::path(OMNIDWA_SOURCE_DIR) / "tools" / std::string(name);
}

std::filesystem::path python_interpreter() {
  if (const char* p = std::getenv("OMNIDWA_PYTHON"); p && *p) return p;
  std::error_code ec;
  if (std::filesystem::exists("/usr/bin/python3", ec)) return "/usr/bin/python3";
  return "python3";
}

}  // namespace omnidwa::cli
