#pragma once
// Static map straight from triangles (issue 16; map.from_triangles): beyond the paper, which
// densifies the mesh (mesh_sampling.hpp) and voxelises the points. Here every voxel a
// triangle's surface passes through gets one point: the area centroid of the mesh's surface
// inside it. Work and memory are proportional to the occupied voxels, not to the densified
// points; triangles are processed in parallel (TBB).
//
// Voxel set: voxel (i, j, k) covers [origin + i s, origin + (i + 1) s) per axis (voxel_grid.hpp).
// Each non-degenerate triangle is clipped (Sutherland-Hodgman) against the closed cube of every
// voxel its bounding box touches (voxel_key of its extreme vertices), by the planes between its
// first and last voxel on each axis only (so a triangle lying in a voxel plane belongs to the
// voxel layer voxel_key gives its vertices); a piece of positive area counts for that voxel. Against the paper's set (a voxel holds a densified vertex): every voxel of the
// paper's set whose surface piece has positive area is in this set; this set may also hold
// voxels that a triangle only grazes (a corner or sliver no densified vertex landed in), and it
// lacks voxels that only a vertex on their lower face touches without area. The point differs:
// the area centroid instead of the mean of the densified vertices (the two agree as the
// spacing goes to 0). Test: MeshSampling.TriangleVoxelsMatchTheDensifiedSet.
#include <vector>

#include "omnidwa/mesh.hpp"

namespace omnidwa {

//! The area centroids of the mesh surface per occupied voxel, sorted by voxel key. Throws
//! std::invalid_argument for a voxel size that is not finite and > 0.
std::vector<Vec3> voxelize_triangles(const std::vector<const TriangleMesh*>& meshes, double voxel_size_m,
                                     const Vec3& origin_W = Vec3::Zero());

}  // namespace omnidwa
