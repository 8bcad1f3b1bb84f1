#pragma once
// The description (omnidwa/config/setting.hpp) of the static map build's settings; keys as in
// a scenario's `map:` block.
#include "omnidwa/config/setting.hpp"
#include "omnidwa/io/map_cache.hpp"

namespace omnidwa::io {

template <class V>
void describe(StaticMapParams& c, V& v) {
  // Lower limits: finer than 1 mm multiplies the points past any budget; voxel keys are
  // (p - origin) / voxel_size as int64, so |origin| and 1 / voxel_size stay small.
  v.number("spacing_m", c.spacing_m, config::Range::in(1e-3, 10.0), "m", "densification: longest sub-triangle edge");
  v.number("voxel_size_m", c.voxel_size_m, config::Range::in(1e-3, 10.0), "m", "voxelisation: voxel edge");
  v.vec3("voxel_origin", c.voxel_origin_W, config::Range::in(-1e6, 1e6), "m", "voxel grid origin (world frame)");
  v.integer("max_points", c.max_points, config::Range::in(1, 1e9), "",
            "budget: densified points of all known meshes (before de-duplication, 24 bytes each), checked before allocating");
  v.number("max_extent_m", c.max_extent_m, config::Range::in(1e-3, 1e6), "m",
           "plausibility: longest side of one placed known or unknown mesh (longer: an error naming the likely unit)");
  v.flag("from_triangles", c.from_triangles,
         "beyond the paper: one point per voxel the mesh surface passes through (area centroid), no densification; false = the paper's densify-then-voxelise (II-B)");
  v.flag("streamed", c.streamed,
         "densify and voxelise slab by slab in parallel (the same points, memory of one slab); false = every densified point in memory");
}

}  // namespace omnidwa::io
