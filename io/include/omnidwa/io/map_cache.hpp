#pragma once
// The static obstacle set O_obs (paper section II-B) built from mesh files, with an on-disk
// cache keyed by the files' content and the build parameters.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "omnidwa/geometry.hpp"
#include "omnidwa/io/mesh_entry.hpp"

namespace omnidwa::io {

//! Parameters of the map build: densification then voxelisation.
struct StaticMapParams {
  double spacing_m = 0.05;                //!< densify(): longest sub-triangle edge [m], > 0
  double voxel_size_m = 0.1;              //!< voxelize(): voxel edge [m], > 0
  Vec3 voxel_origin_W = Vec3::Zero();     //!< voxelize(): grid origin [m], finite
  //! Budget: densified points (before de-duplication) of all meshes; checked before densify()
  //! allocates (io::check_densify_budget). Not part of the cache key (it changes no point).
  std::size_t max_points = 20'000'000;
  //! Plausibility: longest side of one placed mesh [m]; longer is an error naming the likely
  //! unit (io::check_mesh_plausible), before densification. Not part of the cache key.
  double max_extent_m = 2000.0;
  //! Issue 16: densify_and_voxelize() (slab by slab, in parallel, memory of one slab's points
  //! per thread; the same points bit for bit) instead of every densified point in memory and
  //! then voxelize(). Not part of the cache key (it changes no point).
  bool streamed = true;
  //! Issue 16, beyond the paper (default): voxelize_triangles() (triangle_voxeliser.hpp: the
  //! area centroid of the surface in every voxel it passes through; work and memory
  //! proportional to the voxels; spacing_m and the densification budget unused) instead of
  //! densification. Part of the cache key. false = the paper's densify-then-voxelise (section
  //! II-B; the `faithful` profile), streamed or in memory as `streamed` says.
  bool from_triangles = true;

  //! Every problem, naming the field and its value; empty when valid.
  std::vector<std::string> validate() const;
};

struct MapCacheOptions {
  std::filesystem::path dir;  //!< cache directory (created on demand); empty = no cache
  bool enabled = true;        //!< false = neither read nor write the cache
};

struct MapBuildInfo {
  bool cache_hit = false;                       //!< points came from a valid cache file
  bool cache_rebuilt_stale_or_corrupt = false;  //!< a cache file existed but was rejected
  std::string cache_problem;                    //!< why it was rejected (empty otherwise)
  std::string cache_write_error;                //!< the cache could not be written (map still built)
  std::filesystem::path cache_file;             //!< the file looked up (empty without a cache)
  std::uint64_t key = 0;                        //!< cache key (also when no cache is used)
  std::size_t files = 0;
  std::size_t triangles = 0;                    //!< non-degenerate triangles over all files
  std::size_t degenerate_dropped = 0;
  double surface_area_m2 = 0.0;                 //!< of those triangles
  std::size_t densified_points = 0;             //!< sum over files of densify() output sizes
  std::size_t voxels = 0;                       //!< |O_obs|, the size of the result
  double seconds = 0.0;                         //!< wall time of the whole call
};

//! Cache file format version; part of the key. Bump it when the file layout or the
//! output of densify()/voxelize() changes, so old cache files are no longer used.
inline constexpr std::uint32_t kStaticMapCacheVersion = 1;

//! O_obs: load each file (load_mesh), densify(mesh, spacing_m), concatenate in file order,
//! voxelize(points, voxel_size_m, voxel_origin_W). With a cache, a file named after the
//! 64-bit key (FNV-1a of the format version, the params and every file's bytes, in order)
//! is read if valid; a stale or corrupt one is reported in `info` and rebuilt; a new or
//! rebuilt map is written atomically (temp file + rename). A cache that cannot be written
//! is reported in info->cache_write_error, not thrown.
//! Throws std::invalid_argument for bad params or an empty file list, MeshFileError for a
//! bad mesh file.
std::vector<Vec3> build_static_map(const std::vector<std::filesystem::path>& stl_files,
                                   const StaticMapParams& p, const MapCacheOptions& c,
                                   MapBuildInfo* info = nullptr);

//! The same from placed meshes and shapes (world.known_meshes entries, SDF collisions): each
//! entry loaded by load_mesh_entry (pose, scale, then check_mesh_plausible with map.max_extent_m,
//! map.voxel_size_m and map.max_points) before densification. The key hashes every file's
//! bytes and, for an entry that is not the identity, its placement (mesh_entry_key_bytes):
//! identity entries give the same key and points as the file overload.
std::vector<Vec3> build_static_map_entries(const std::vector<MeshEntry>& entries, const StaticMapParams& p,
                                           const MapCacheOptions& c, MapBuildInfo* info = nullptr);

//! The plausibility limits build_static_map applies with these params.
MeshPlausibility mesh_plausibility(const StaticMapParams& p);

//! $OMNIDWA_CACHE_DIR, else $XDG_CACHE_HOME/omnidwa, else $HOME/.cache/omnidwa, else empty
//! (no cache). Empty variables count as unset.
std::filesystem::path default_cache_dir();

//! The cache key build_static_map() uses for these files and params (reads the files).
std::uint64_t static_map_cache_key(const std::vector<std::filesystem::path>& stl_files,
                                   const StaticMapParams& p);

}  // namespace omnidwa::io
