#pragma once
// Unknown obstacles O_u (paper section II-B, last paragraph): depth-camera points within the
// range of interest are voxelised and kept as a set of "newly discovered" obstacle points,
// separate from the static map O_obs. |O_u| > 0 switches the planner to Agile weights (eq. 9).
//
// Pipeline of one integrate() call, in this order:
//   1. non-finite points are dropped (counted);
//   2. range filter: kept iff range_min_m <= |p - sensor_origin| <= range_max_m;
//   3. voxel filter: one centroid per voxel of THIS frame (grid of voxel_key(), origin 0);
//   4. static rejection: a centroid with a static point closer than
//      static_detection_threshold_m (static_map->any_closer_than, strict <, eq. 1 rule) is a
//      known obstacle and dropped;
//   5. merge: each surviving centroid replaces the stored centroid of its voxel and stamps it
//      with stamp_s (a stamp older than the stored one leaves that voxel unchanged).
// Persistence policy (TTL): a voxel lives while now - stamp < ttl_s. Re-observing it (a
// surviving centroid in the same voxel) refreshes its stamp; a voxel not re-observed for
// ttl_s is removed by expire(now) (integrate(stamp) first expires at stamp). There is no
// free-space clearing by ray casting: the TTL alone forgets obstacles that moved or left the
// view, and it is also the hysteresis of the Agile switch (eq. 9) - Agile stays on for ttl_s
// after the last unknown point was seen. If more than max_voxels remain, the oldest stamps
// are evicted first (ties: lowest voxel key first).
//
// Phantom-obstacle rejection (issue 15, beyond the paper; confirm_frames 1 = the paper): a
// voxel enters O_u (query(), points(), size()) only once confirm_frames depth frames have
// observed it (a surviving centroid in that voxel; each frame counts once). Until then it is
// a candidate: stored (voxels(), with its hit count) but invisible to the planner, cleared by
// the memory's rules like any voxel, and dropped when it is still unconfirmed confirm_window_s
// after its first observation (expire(now) and integrate(stamp), in both memories). A depth
// outlier (noise) rarely lands in the same voxel in two frames; a real surface does in every
// frame. Cost: a new obstacle appears (confirm_frames - 1) frames later.
//
// Static map reach: pass a map that holds every static point within range_max_m +
// static_detection_threshold_m of the sensor (e.g. LocalMap::global(), not a local subset
// smaller than the camera range), or static surfaces beyond it are taken as unknown.
//
// Memory policies (UnknownObstacleParams::memory; issue 13):
//   Ttl      the paper's policy above, exactly (the default for now). The depth-frame
//            overload of integrate() is then integrate(frame.points_W, frame.T_W_C.p_W, ...);
//            clear_seen_through() and forget_outside() do nothing.
//   Raycast  an occupancy memory that forgets only what it has seen to be free: no TTL
//            (expire() does nothing). A stored voxel is removed when
//            (a) a depth frame sees through it (clear_seen_through(), which the depth-frame
//                integrate() runs before it merges the frame's points): its cube
//                [key * voxel_size_m, (key + 1) * voxel_size_m) is projected into the image
//                (the bounding box of its 8 projected corners, by pixel area), and it is
//                cleared iff the frame is not older than the voxel's stamp, every corner is
//                at depth >= the camera's min range (and > 0), the box lies wholly inside the
//                image and is at least one pixel across both ways (the camera resolves it),
//                z_far + margin < the camera's max range, and every covered pixel holds a
//                valid depth > z_far + margin, where z_far is the depth of the cube's farthest
//                corner and margin = clear_margin_m + clear_margin_per_m2 * z_far^2 (depth
//                noise). kNoReturn (+inf, "nothing within max range") passes, kNoInfo (0)
//                never does. A voxel occluded by something nearer, partly or wholly out of
//                view, too near, too far or too small in the image is kept. Cost:
//                O(pixels) for a min-pyramid of the image plus O(1) (<= 64 reads) per voxel,
//                not a ray march per pixel; the pyramid may read a few pixels around a large
//                box, which errs only towards keeping;
//            (b) it leaves the local box: forget_outside(centre_W) removes every voxel whose
//                centroid is farther than local_box_half_extent_m from centre_W on some world
//                axis (call it with the vehicle position, e.g. once per cycle);
//            (c) max_voxels eviction, as above (oldest observation first).
//            A voxel vacated by a moving obstacle is therefore cleared as soon as the camera
//            sees the background (or nothing within range) through it; out of view it stays
//            until it is seen through or leaves the local box. The point-cloud overload of
//            integrate() inserts only (it has no camera model to clear with).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "omnidwa/depth_frame.hpp"
#include "omnidwa/obstacle_map.hpp"
#include "omnidwa/voxel_grid.hpp"

namespace omnidwa {

//! How O_u forgets (see the file comment).
enum class ObstacleMemory { Ttl, Raycast };

struct UnknownObstacleParams {
  double range_min_m = 0.2;                   //!< range of interest from the sensor origin
  double range_max_m = 5.0;
  double voxel_size_m = 0.1;
  double static_detection_threshold_m = 0.25; //!< closer than this to O_obs = known, dropped
  double ttl_s = 2.0;                         //!< a voxel not re-observed this long is removed
  std::size_t max_voxels = 20000;
  ObstacleMemory memory = ObstacleMemory::Raycast;  //!< Ttl: the paper (ttl_s); Raycast: the fields below
  //! Raycast: forget_outside(c) keeps voxels within c +- this on every world axis. Keep it
  //! >= range_max_m, or points just seen can fall outside the box at once.
  double local_box_half_extent_m = 5.0;
  double clear_margin_m = 0.1;       //!< Raycast: a pixel must see this far past a voxel's far corner
  double clear_margin_per_m2 = 0.0;  //!< Raycast: + this * depth^2 (depth noise grows as z^2) [1/m]
  //! Phantom rejection: frames that must observe a voxel before it enters O_u (1 = the paper,
  //! and the default: at 2, the voxels of a moving threat move on before a second frame sees
  //! them, and safety/corridor_threat_twice collided in 1 of 20 trials that succeed at 1; the
  //! fault scenarios with depth noise set 2, docs/reliability.md).
  int confirm_frames = 1;
  //! A candidate not confirmed this long after its first observation is dropped [s].
  double confirm_window_s = 0.5;
  std::vector<std::string> validate() const;
};

enum class IntegrateStatus { Ok, InvalidInput };

//! What the last integrate() did. Point counts for steps 1-2, voxel counts for 3-5.
struct UnknownIntegrateStats {
  IntegrateStatus status = IntegrateStatus::Ok;
  std::size_t input_points = 0;
  std::size_t dropped_non_finite = 0;  //!< points
  std::size_t dropped_range = 0;       //!< points outside [range_min_m, range_max_m]
  std::size_t frame_voxels = 0;        //!< voxels of this frame after the range filter
  std::size_t dropped_static = 0;      //!< frame voxels near the static map
  std::size_t kept = 0;                //!< frame voxels merged (= inserted + refreshed + stale)
  std::size_t inserted = 0;            //!< new voxels
  std::size_t refreshed = 0;           //!< voxels re-observed
  std::size_t expired = 0;             //!< removed by the TTL at stamp_s
  std::size_t cleared = 0;             //!< Raycast: removed because this frame saw through them
  std::size_t evicted = 0;             //!< removed by max_voxels
  std::size_t confirmed = 0;           //!< candidates confirmed by this frame
  std::size_t unconfirmed_dropped = 0; //!< candidates dropped (confirm_window_s) at stamp_s
};

class UnknownObstacleMap {
 public:
  struct Voxel {
    VoxelKey key;
    Vec3 centroid_W = Vec3::Zero();
    double stamp_s = 0.0;  //!< time of the last observation
    int hits = 1;          //!< frames that observed it (counted up to confirm_frames)
    double first_s = 0.0;  //!< time of the first observation (of this candidacy)
  };

  //! Invalid params are reported by problems(); integrate() then returns InvalidInput.
  explicit UnknownObstacleMap(UnknownObstacleParams params = {});
  ~UnknownObstacleMap();
  UnknownObstacleMap(const UnknownObstacleMap&) = delete;
  UnknownObstacleMap& operator=(const UnknownObstacleMap&) = delete;

  //! One depth frame in the world frame. InvalidInput (nothing changes) when the params are
  //! invalid or sensor_origin_W / stamp_s are not finite (or |origin| > 1e9 m); non-finite
  //! points are only dropped. static_map may be null (no static rejection). Never throws;
  //! reuses its buffers (allocates when the cloud or the set grows, and on a query rebuild).
  //! Raycast: inserts only (no TTL, no clearing).
  const UnknownIntegrateStats& integrate(const std::vector<Vec3>& cloud_W, const Vec3& sensor_origin_W,
                                         double stamp_s, const DistanceQuery* static_map);
  //! One depth frame: sensor origin frame.T_W_C.p_W, points frame.points_W. Ttl: exactly the
  //! overload above. Raycast: first clear_seen_through(frame, stamp_s) (counted in cleared),
  //! then steps 1-5 without a TTL; InvalidInput (nothing changes) also when !frame.valid().
  const UnknownIntegrateStats& integrate(const DepthFrame& frame, double stamp_s, const DistanceQuery* static_map);
  //! Ttl: removes voxels with now_s - stamp_s >= ttl_s; returns how many. Non-finite now:
  //! none. Raycast: does nothing (returns 0). Both: drops the candidates whose
  //! confirm_window_s has passed (not counted: they were not in O_u).
  std::size_t expire(double now_s);
  //! Raycast: removes the voxels `frame` sees through (file comment, (a)); returns how many.
  //! Ttl, invalid params or frame, or a non-finite stamp: does nothing (returns 0).
  std::size_t clear_seen_through(const DepthFrame& frame, double stamp_s);
  //! Raycast: removes the voxels whose centroid is outside centre_W +- local_box_half_extent_m
  //! (on some world axis); returns how many. Ttl, invalid params, non-finite centre: 0.
  std::size_t forget_outside(const Vec3& centre_W);
  void clear();

  //! KD-tree over the current centroids, in voxel-key order; rebuilt only when a centroid
  //! was added, removed or moved (a stamp-only refresh keeps it). Valid until the next
  //! integrate / expire / clear.
  const DistanceQuery& query() const { return *query_; }
  const std::vector<Vec3>& points() const { return query_->points(); }
  //! Every stored voxel, confirmed and candidates (hits < confirm_frames), sorted by key.
  const std::vector<Voxel>& voxels() const { return voxels_; }
  //! The confirmed voxels: |O_u| as the planner sees it (= points().size()).
  std::size_t size() const { return confirmed_; }
  bool empty() const { return confirmed_ == 0; }
  bool confirmed(const Voxel& v) const { return v.hits >= params_.confirm_frames; }
  //! Incremented at every query rebuild.
  std::uint64_t revision() const { return revision_; }
  const UnknownIntegrateStats& last_stats() const { return stats_; }
  const UnknownObstacleParams& params() const { return params_; }
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  void rebuild_query();
  std::size_t evict_over_capacity();
  const UnknownIntegrateStats& integrate_impl(const std::vector<Vec3>& cloud_W, const Vec3& sensor_origin_W,
                                              double stamp_s, const DistanceQuery* static_map,
                                              const DepthFrame* frame);
  std::size_t remove_seen_through(const DepthFrame& frame, double stamp_s);  // no query rebuild
  // Removes unconfirmed candidates first seen confirm_window_s or more before now_s; returns
  // how many; no query rebuild (they were not in it).
  std::size_t drop_unconfirmed(double now_s);
  // Removes voxels_ entries matching pred; whether a confirmed one was among them.
  template <class Pred>
  bool remove_voxels(Pred pred, std::size_t& removed);

  UnknownObstacleParams params_;
  std::vector<std::string> problems_;
  std::vector<Voxel> voxels_;  // sorted by key, unique keys
  std::vector<Voxel> merged_;  // scratch
  VoxelAccumulator voxels_of_frame_;  // scratch: this frame's points by voxel
  std::vector<Voxel> frame_;   // scratch: this frame's surviving centroids
  std::vector<std::size_t> order_;  // scratch: eviction order
  DepthMinPyramid pyramid_;         // scratch: Raycast clearing
  std::unique_ptr<KdTreeMap> query_;
  std::uint64_t revision_ = 0;
  std::size_t confirmed_ = 0;  // confirmed voxels (= the query's points)
  bool confirmed_removed_ = false;  // the last remove_seen_through removed a confirmed voxel
  UnknownIntegrateStats stats_;
};

}  // namespace omnidwa
