// Fuzz target: io::load_mesh (STL validation, then assimp) on a file of arbitrary bytes. The
// first byte picks the extension (.stl, .ply, .obj) so every reader path is reached. A finding
// is anything but a MeshFileError: a crash, a sanitizer report, an escaping exception, an
// allocation over libFuzzer's -malloc_limit_mb (the mesh budget must refuse it first).
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "fuzz_common.hpp"
#include "omnidwa/io/mesh_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const kExt[] = {".stl", ".ply", ".obj"};
  const auto file = omnidwa::fuzz::scratch_file(data + 1, size - 1, kExt[data[0] % 3]);
  try {
    omnidwa::io::MeshLoadStats stats;
    const auto mesh = omnidwa::io::load_mesh(file, &stats);
    // A loaded mesh keeps its promises: finite vertices, indices in range, >= 1 triangle.
    if (mesh.triangles.empty()) __builtin_trap();
    for (const auto& v : mesh.vertices_W)
      if (!v.allFinite()) __builtin_trap();
    for (const auto& t : mesh.triangles)
      for (const auto i : t)
        if (i >= mesh.vertices_W.size()) __builtin_trap();
  } catch (const omnidwa::io::MeshFileError&) {
  }
  return 0;
}
