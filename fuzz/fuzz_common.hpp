#pragma once
// Shared by the fuzz targets: a per-process scratch file for loaders that read from disk.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace omnidwa::fuzz {

//! Writes the input to <tmp>/omnidwa-fuzz-<pid>/input<ext> and returns the path.
inline std::filesystem::path scratch_file(const std::uint8_t* data, std::size_t size, const std::string& ext) {
  const auto dir = std::filesystem::temp_directory_path() / ("omnidwa-fuzz-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / ("input" + ext);
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return file;
}

}  // namespace omnidwa::fuzz
