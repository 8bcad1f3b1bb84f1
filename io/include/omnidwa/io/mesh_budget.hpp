#pragma once
// The one place where mesh input is bounded before it is allocated (docs/reliability.md):
// which files may be read at all, how large a file and the counts its header claims may be,
// how far a vertex may lie from the origin, and how many points a densified map may hold.
// Every mesh reader (load_mesh, the static-map build and its cache key) calls these; a later
// reader (units, SDF worlds) should too. Each check throws MeshFileError (or, for the map
// budget, std::invalid_argument) naming the file, the value found and the limit, and says
// what to change.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

#include "omnidwa/mesh.hpp"

namespace omnidwa::io {

struct MeshBudget {
  std::uint64_t max_file_bytes = std::uint64_t{1} << 30;  //!< 1 GiB; larger files are refused unread
  std::uint64_t max_vertices = 50'000'000;                //!< claimed by a header or read
  std::uint64_t max_faces = 50'000'000;
  double max_coordinate_m = 1e5;                           //!< |x|, |y|, |z| of every vertex
};

//! The file must exist, be a regular file (not a directory, device such as /dev/zero, FIFO or
//! socket) and at most max_file_bytes long; a PLY header's element counts must fit the file
//! (a vertex or face needs at least a byte per property) and the budget. Reads at most the
//! first 64 KiB. Returns the file size.
std::uint64_t check_mesh_file(const std::filesystem::path& file, const MeshBudget& budget = {});

//! True when `head` starts with "ply" in any case: what assimp takes for PLY content (only
//! "ply" itself is a valid PLY; check_ply_header refuses the other cases).
bool has_ply_magic(std::string_view head);

//! The PLY part of check_mesh_file on the file's bytes (or its first part), for tests and
//! fuzzing; `file_bytes` is the whole file's size. Not a PLY (no "ply" line): no check; a PLY header without end_header is refused.
void check_ply_header(const std::filesystem::path& file, std::string_view head, std::uint64_t file_bytes,
                      const MeshBudget& budget = {});

//! Every vertex within max_coordinate_m: else the error names the mesh's extent (bounding
//! box), the limit and suggests checking the units (a mesh in millimetres is 1000 x too big).
void check_mesh_extent(const TriangleMesh& mesh, const std::filesystem::path& file, const MeshBudget& budget = {});

//! The static map's budget: the densified points (before de-duplication) of all meshes at
//! spacing_m must not exceed max_points. Counts without allocating (densified_point_count)
//! and throws std::invalid_argument naming the files, their extent, the count reached and
//! the cap (map.max_points), and what to change.
void check_densify_budget(const std::vector<const TriangleMesh*>& meshes,
                          const std::vector<std::filesystem::path>& files, double spacing_m, std::size_t max_points);

//! `files` without repeats (same file by canonical path; first occurrence kept, order kept):
//! a mesh listed many times is read once.
std::vector<std::filesystem::path> unique_mesh_files(const std::vector<std::filesystem::path>& files);

}  // namespace omnidwa::io
