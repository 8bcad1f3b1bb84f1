// `omnidwa map-stats MESH|WORLD.sdf...`: builds the static map O_obs (densify + voxelize, with
// the on-disk cache) and prints its statistics. A Gazebo world (.sdf, .world) adds its models'
// collisions (io::load_sdf_world; --model-path for model:// URIs).
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <filesystem>
#include <limits>
#include <memory>

#include "command.hpp"
#include "omnidwa/io/map_cache.hpp"
#include "omnidwa/io/sdf_world.hpp"

namespace {

struct MapStatsOptions {
  std::vector<std::filesystem::path> files;
  omnidwa::io::StaticMapParams params;
  std::filesystem::path cache_dir;
  bool no_cache = false;
  bool densify = false;
  omnidwa::io::SdfWorldOptions sdf;
};

bool is_sdf(const std::filesystem::path& f) { return f.extension() == ".sdf" || f.extension() == ".world"; }

std::function<int()> setup_map_stats(CLI::App& sub) {
  auto o = std::make_shared<MapStatsOptions>();
  sub.add_option("files", o->files,
                 "mesh files (STL binary/ASCII or any format assimp reads) or Gazebo worlds (.sdf, .world)")
      ->required();
  sub.add_option("--model-path", o->sdf.model_paths, "SDF worlds: a folder searched for model://NAME (repeatable; then "
                                                     "$GAZEBO_MODEL_PATH)");
  sub.add_option("--plane-size", o->sdf.plane_size_m, "SDF worlds: side of the square a <plane> becomes [m]")
      ->capture_default_str();
  sub.add_flag("--densify", o->densify,
               "the paper's densify-then-voxelise (II-B, map.from_triangles: false) instead of straight from the triangles");
  sub.add_option("--spacing", o->params.spacing_m, "densification spacing [m] (with --densify)")->capture_default_str();
  sub.add_option("--voxel", o->params.voxel_size_m, "voxel size [m]")->capture_default_str();
  auto* dir = sub.add_option("--cache-dir", o->cache_dir,
                             "cache directory (default: $OMNIDWA_CACHE_DIR, $XDG_CACHE_HOME/omnidwa, ~/.cache/omnidwa)");
  auto* off = sub.add_flag("--no-cache", o->no_cache, "neither read nor write the map cache");
  dir->excludes(off);

  return [o, dir]() -> int {
    namespace io = omnidwa::io;
    io::MapCacheOptions c;
    c.enabled = !o->no_cache;
    c.dir = dir->count() ? o->cache_dir : io::default_cache_dir();
    io::MapBuildInfo info;
    std::vector<io::MeshEntry> entries;
    for (const auto& f : o->files) {
      if (!is_sdf(f)) {
        entries.emplace_back(f);
        continue;
      }
      const io::SdfWorld w = io::load_sdf_world(f, o->sdf);
      fmt::print("sdf world:        {} ({}): {} models, {} known collisions, {} unknown (not mapped)\n", w.world_name,
                 f.string(), w.models.size(), w.known.size(), w.unknown.size());
      entries.insert(entries.end(), w.known.begin(), w.known.end());
    }
    o->params.from_triangles = !o->densify;
    const auto points = io::build_static_map_entries(entries, o->params, c, &info);

    const double inf = std::numeric_limits<double>::infinity();
    omnidwa::Vec3 lo = omnidwa::Vec3::Constant(inf), hi = omnidwa::Vec3::Constant(-inf);
    for (const auto& p : points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    std::string cache;
    if (!c.enabled || c.dir.empty())
      cache = c.enabled ? "disabled (no cache directory)" : "disabled (--no-cache)";
    else if (info.cache_hit)
      cache = "hit " + info.cache_file.string();
    else if (info.cache_rebuilt_stale_or_corrupt)
      cache = "miss, rebuilt (" + info.cache_problem + ")";
    else
      cache = "miss, written " + info.cache_file.string();
    if (!info.cache_write_error.empty()) cache += "; not written: " + info.cache_write_error;

    fmt::print("files:            {}\n", info.files);
    fmt::print("triangles:        {} (degenerate dropped: {})\n", info.triangles, info.degenerate_dropped);
    fmt::print("surface area:     {:.4f} m^2\n", info.surface_area_m2);
    if (o->params.from_triangles)
      fmt::print("method:           from the triangles (area centroid per voxel; --densify: the paper's)\n");
    else
      fmt::print("densified points: {} (spacing {} m)\n", info.densified_points, o->params.spacing_m);
    fmt::print("voxels |O_obs|:   {} (voxel {} m)\n", info.voxels, o->params.voxel_size_m);
    if (points.empty())
      fmt::print("bounds O_obs:     (empty)\n");
    else
      fmt::print("bounds O_obs:     [{:.3f}, {:.3f}, {:.3f}] .. [{:.3f}, {:.3f}, {:.3f}] m\n", lo.x(), lo.y(), lo.z(),
                 hi.x(), hi.y(), hi.z());
    fmt::print("cache:            {}\n", cache);
    fmt::print("cache key:        {:016x}\n", info.key);
    fmt::print("build seconds:    {:.3f}\n", info.seconds);
    return 0;
  };
}

static omnidwa::cli::Registrar reg_map_stats{{"map-stats", "build the static map O_obs from mesh files and print its statistics", setup_map_stats}};

}  // namespace
