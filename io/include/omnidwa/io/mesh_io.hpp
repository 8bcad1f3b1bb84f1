#pragma once
// Mesh files: loading (STL binary/ASCII validated here, then parsed by assimp; any other
// format assimp reads) and deterministic binary STL output.
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "omnidwa/io/mesh_budget.hpp"
#include "omnidwa/mesh.hpp"

namespace omnidwa::io {

//! A mesh file could not be read or written. what() is "<file>: <problem>".
class MeshFileError : public std::runtime_error {
 public:
  MeshFileError(const std::filesystem::path& file, const std::string& problem);
  const std::filesystem::path& file() const { return file_; }
  const std::string& problem() const { return problem_; }

 private:
  std::filesystem::path file_;
  std::string problem_;
};

//! What load_mesh() found in a file.
struct MeshLoadStats {
  std::string format;                      //!< "stl-binary", "stl-ascii" or the extension ("obj", ...)
  std::size_t triangles_read = 0;          //!< triangles in the file (after triangulation)
  std::size_t degenerate_dropped = 0;      //!< of those, dropped by omnidwa::is_degenerate
  std::size_t non_triangles_dropped = 0;   //!< point and line primitives ignored
  std::string up_axis;                     //!< COLLADA: the file's <up_axis> (X_UP, Y_UP, Z_UP); else empty
};

//! Loads a triangle mesh [m, world frame = file frame]. Node transforms of scene formats
//! are baked in. Vertices with bit-identical positions are welded (normals are ignored, so
//! a unit cube has 8 vertices). Degenerate triangles are dropped and counted in `stats`.
//! An .stl is validated before parsing: missing/unreadable or empty file, truncated header,
//! triangle count vs file size, truncated data, non-finite vertices (triangle index given),
//! malformed ASCII. Throws MeshFileError naming the file and the problem for those, for
//! files assimp cannot read, and for meshes without a single non-degenerate triangle.
//! Before reading, check_mesh_file (regular file, size, a PLY header's counts against the
//! file size) and after, check_mesh_extent (mesh_budget.hpp), both with `budget`.
//! A Git LFS pointer file (a clone without git-lfs) is refused by name, with the fix.
//! COLLADA (.dae): the unit (<unit meter>) is applied and the document's <up_axis> honoured:
//! Y_UP (the default) and X_UP files are rotated into omnidwa's Z-up world, Z_UP files are
//! taken as they are (assimp alone would turn Z_UP files to Y-up: (x, y, z) -> (x, z, -y)).
TriangleMesh load_mesh(const std::filesystem::path& file, MeshLoadStats* stats = nullptr, const MeshBudget& budget = {});

//! Writes `mesh` as binary STL: 80-byte header (header_text, zero padded), uint32 count,
//! per triangle the unit normal from the winding (right hand; zero when degenerate), three
//! vertices as float32 little-endian, attribute 0. Same mesh and header -> same bytes on any
//! host. Written to a temporary file then renamed over `file`.
//! Throws std::invalid_argument when header_text is longer than 80 bytes or starts with
//! "solid" (readers would take the file for ASCII), or the mesh has a non-finite vertex or
//! a bad index; MeshFileError when the file cannot be written.
void write_stl_binary(const TriangleMesh& mesh, const std::filesystem::path& file,
                      std::string_view header_text = "omnidwa binary STL");

}  // namespace omnidwa::io
