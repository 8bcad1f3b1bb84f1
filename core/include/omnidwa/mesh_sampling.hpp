#pragma once
// Static map construction, paper section II-B: recursive densification of an STL mesh by
// bisection of triangle edges, then voxelisation to centroids (the set O_obs).
#include <cstddef>
#include <vector>

#include "omnidwa/mesh.hpp"

namespace omnidwa {

//! Densifies every non-degenerate triangle by recursive longest-edge bisection until
//! every sub-triangle's longest edge is <= spacing_m, and returns the distinct vertices of
//! all sub-triangles (exact duplicates removed, order deterministic).
//!
//! Bound: every point x of the original surface lies in some final sub-triangle T whose
//! edges are all <= s. The distance from x to the nearest vertex of T is at most
//! s / sqrt(3): for an acute (or right) T the farthest point from the vertices is the
//! circumcentre, at the circumradius R = a / (2 sin A) taken at the largest angle A in
//! [60, 90] deg, so R <= s / (2 sin 60) = s / sqrt(3); for an obtuse T the farthest point
//! lies on the longest edge, within half that edge (<= s / 2 < s / sqrt(3)) of one of
//! its end points or closer to the third vertex. See densification_bound().
std::vector<Vec3> densify(const TriangleMesh& mesh, double spacing_m);

//! The number of points densify() produces before removing duplicates (3 per final
//! sub-triangle), counted without storing them (O(depth) memory) and stopping as soon as it
//! exceeds `limit` (then returns limit + 1): the budget check before densify() allocates.
std::size_t densified_point_count(const TriangleMesh& mesh, double spacing_m, std::size_t limit);

//! The paper's static map, streamed (issue 16): the same points, bit for bit and in the same
//! order, as voxelize(concatenation of densify(*m, spacing_m) over meshes, voxel_size_m,
//! origin_W), without holding the densified points. The space is cut into slabs of
//! slab_voxels voxel columns (voxel_key's first index); each slab bisects only the
//! sub-triangles that reach it, sorts and de-duplicates its own points (densify()'s rule, per
//! mesh) and sums them per voxel in that order, so memory is proportional to one slab's points
//! per thread plus the voxels; slabs run in parallel (TBB). *densified_points (if given):
//! the sum over meshes of densify()'s point counts. Throws std::invalid_argument for a spacing,
//! voxel size or slab width that is not positive.
std::vector<Vec3> densify_and_voxelize(const std::vector<const TriangleMesh*>& meshes, double spacing_m, double voxel_size_m,
                                       const Vec3& origin_W = Vec3::Zero(), std::size_t* densified_points = nullptr,
                                       int slab_voxels = 16);

//! The bound above: s / sqrt(3) [m].
double densification_bound(double spacing_m);

}  // namespace omnidwa
