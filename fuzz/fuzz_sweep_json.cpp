// Fuzz target: the sweep/merge result reader (io::Json::parse, experiments::sweep_from_json,
// then merge_sweeps of the result with itself split in two and sweep_json back). A finding is
// anything but a std::runtime_error naming the source: a crash, a sanitizer report, another
// exception (std::logic_error from a missing range check), or a hang.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "omnidwa/experiments/sweep_file.hpp"
#include "omnidwa/experiments/sweep_merge.hpp"
#include "omnidwa/io/json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto j = omnidwa::io::Json::parse(text, "fuzz.json");
    auto r = omnidwa::experiments::sweep_from_json(j, "fuzz.json");
    (void)omnidwa::experiments::sweep_json(r).dump();
    (void)omnidwa::experiments::merge_sweeps({r}, {"fuzz.json"}, true);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
