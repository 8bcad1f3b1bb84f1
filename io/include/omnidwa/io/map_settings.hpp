#pragma once
// The description (omnidwa/config/setting.hpp) of the static map build's settings; keys as in
// a scenario's `map:` block.
#include "omnidwa/config/setting.hpp"
#include "omnidwa/io/map_cache.hpp"

namespace omnidwa::io {

template <class V>
void describe(StaticMapParams& c, V& v) {
  v.number("spacing_m", c.spacing_m, config::Range::positive(), "m", "densification: longest sub-triangle edge");
  v.number("voxel_size_m", c.voxel_size_m, config::Range::positive(), "m", "voxelisation: voxel edge");
  v.vec3("voxel_origin", c.voxel_origin_W, "m", "voxel grid origin (world frame)");
}

}  // namespace omnidwa::io
