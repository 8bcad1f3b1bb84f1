#pragma once
// Where the CLI finds its helper scripts (tools/*.py, tools/report/) and the Python that runs them.
#include <filesystem>
#include <string_view>

namespace omnidwa::cli {

//! tools/NAME: $OMNIDWA_TOOLS_DIR/NAME, else the installed share/omnidwa/tools/NAME next to
//! the executable, else the source tree the binary was built from.
std::filesystem::path tool_script_path(std::string_view name);

//! $OMNIDWA_PYTHON if set, else Debian's /usr/bin/python3 (it sees Debian's
//! python3-matplotlib; a python3 found earlier on PATH may not), else "python3".
std::filesystem::path python_interpreter();

}  // namespace omnidwa::cli
