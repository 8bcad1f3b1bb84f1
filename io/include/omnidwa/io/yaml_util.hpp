#pragma once
// The light face of the strict YAML config layer: the error every config adapter throws, and
// plain file reading. The YAML reader itself (StrictMap, typed getters) is yaml_strict.hpp and
// the description visitor config_yaml.hpp; both include yaml-cpp, so only .cpp files include them.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace omnidwa::io {

//! A config file that cannot be read, parsed or accepted. what() is the full message, of the
//! form "FILE:LINE: what went wrong" (LINE is 1-based; omitted when no single line is to
//! blame, e.g. a list of validate() problems, each of which then carries its own line).
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string source, int line, const std::string& message);

  //! The file (or source name) the error is about.
  const std::string& source() const noexcept { return source_; }
  //! 1-based line of the offending node, 0 when unknown or not a single line.
  int line() const noexcept { return line_; }

 private:
  std::string source_;
  int line_;
};

//! "FILE:LINE: message" (or "FILE: message" when line <= 0): the one place the format lives.
std::string format_location(std::string_view source, int line, std::string_view message);

//! The whole file as text. Throws ConfigError naming the file if it cannot be opened or read.
std::string read_text_file(const std::filesystem::path& file);

}  // namespace omnidwa::io
