// Fuzz target: the vehicle file reader (io::parse_vehicle_yaml). A finding is anything but a
// ConfigError: a crash, a sanitizer report, another exception, or a returned model that its
// own validate() rejects.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "omnidwa/io/vehicle_io.hpp"
#include "omnidwa/io/yaml_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto model = omnidwa::io::parse_vehicle_yaml(text, "fuzz.yaml");
    if (!model.validate().empty()) __builtin_trap();
  } catch (const omnidwa::io::ConfigError&) {
  }
  return 0;
}
