// Fuzz target: the scenario reader (sim::parse_scenario_yaml), relative paths resolved against
// the repository's scenarios/ folder so the seeds' vehicle and path files are found. A finding
// is anything but a ConfigError / MeshFileError: a crash, a sanitizer report, another
// exception, a hang (timeout) or an allocation over -malloc_limit_mb.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "omnidwa/io/mesh_io.hpp"
#include "omnidwa/io/yaml_util.hpp"
#include "omnidwa/sim/scenario_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)omnidwa::sim::parse_scenario_yaml(text, "fuzz.yaml", OMNIDWA_SOURCE_DIR "/scenarios");
  } catch (const omnidwa::io::ConfigError&) {
  } catch (const omnidwa::io::MeshFileError&) {
  }
  return 0;
}
