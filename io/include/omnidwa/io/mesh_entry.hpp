#pragma once
// One piece of a world's static geometry: a mesh file or a shape made in code (an SDF box,
// cylinder, sphere or plane), placed in the world by a pose and a per-axis scale. What
// `world.known_meshes` / `unknown_meshes` entries and an SDF world's collisions become.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "omnidwa/geometry.hpp"
#include "omnidwa/io/mesh_io.hpp"
#include "omnidwa/mesh.hpp"

namespace omnidwa::io {

class Json;

struct MeshEntry {
  std::filesystem::path file;  //!< the mesh file; empty for a shape (then `shape` holds it)
  TriangleMesh shape;          //!< file empty: the geometry in the entry frame M [m]
  Pose T_W_M;                  //!< p_W = T_W_M.transform(scale .* p_M)
  Vec3 scale = Vec3::Ones();   //!< per-axis scale in M, applied before the pose (SDF <scale>)
  std::string name;            //!< for messages and reports ("house::wall::collision"); may be empty

  MeshEntry() = default;
  //! The short form: a file with no pose and scale 1 (`known_meshes: [file.stl]`).
  explicit MeshEntry(std::filesystem::path f) : file(std::move(f)) {}

  //! No pose (identity, bit for bit) and scale exactly 1.
  bool is_identity() const;
  //! "file" or the name, plus " (pose ..., scale ...)" when not the identity.
  std::string describe() const;
  //! Every problem: non-finite pose or scale, a quaternion that is not unit (1e-6), a scale
  //! component that is 0, neither a file nor a shape. Names `where` and the value.
  std::vector<std::string> validate(const std::string& where = "mesh") const;
};

//! Limits on one placed mesh, checked before any densification or voxelisation: a mesh whose
//! extent or estimated voxel count is beyond them is almost always in the wrong unit.
struct MeshPlausibility {
  double max_extent_m = 2000.0;           //!< longest side of the placed mesh's bounding box
  double voxel_size_m = 0.1;              //!< the map's voxel edge, for the estimate
  std::uint64_t max_voxels = 20'000'000;  //!< estimated surface voxels (area / voxel^2)
};

//! p -> T.transform(scale .* p) for every vertex; a negative scale determinant reverses each
//! triangle's winding so outward normals stay outward. No allocation beyond the copy.
TriangleMesh transform_mesh(TriangleMesh mesh, const Pose& T_W_M, const Vec3& scale);

//! The entry's geometry in W: load_mesh(file) (or the shape), scaled, placed, then checked
//! with check_mesh_plausible. Throws MeshFileError (file entries) or std::invalid_argument
//! (shapes) naming the entry.
TriangleMesh load_mesh_entry(const MeshEntry& e, const MeshPlausibility& limits = {}, MeshLoadStats* stats = nullptr);

//! Throws MeshFileError on `source` when the mesh's bounding box has a side longer than
//! limits.max_extent_m or its surface area / voxel_size^2 exceeds limits.max_voxels: the
//! message names the extent, the voxel estimate, the limit, and the likely unit (millimetres,
//! centimetres, inches) with the `scale:` that would fix it.
void check_mesh_plausible(const TriangleMesh& mesh_W, const std::filesystem::path& source, const MeshPlausibility& limits);

//! `entries` without exact repeats (same file by canonical path, same pose and scale; shapes
//! are never merged), first occurrence kept, order kept.
std::vector<MeshEntry> unique_mesh_entries(const std::vector<MeshEntry>& entries);

//! Bytes that identify the entry's placement and, for a shape, its geometry (empty for an
//! identity file entry): part of the static map's cache key beside the file's bytes.
std::string mesh_entry_key_bytes(const MeshEntry& e);

//! {"file": absolute path or "", "name", "p": [x, y, z], "q": [w, x, y, z], "scale": [x, y, z]} and,
//! for a shape, "vertices": [x0, y0, z0, ...] (frame M) and "triangles": [i0, j0, k0, ...]: how a
//! scenario's geometry (scenario.json) records an entry for `omnidwa view` and the report.
Json mesh_entry_json(const MeshEntry& e);
//! The inverse; throws std::runtime_error naming the missing or malformed member.
MeshEntry mesh_entry_from_json(const Json& j);

}  // namespace omnidwa::io
