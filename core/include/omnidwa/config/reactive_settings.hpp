#pragma once
// The descriptions (config/setting.hpp) of the reactive layer's settings: unknown obstacles
// (O_u), the threat tracker, evasion and the supervisor, and the local static map.
#include "omnidwa/config/setting.hpp"
#include "omnidwa/evasion.hpp"
#include "omnidwa/facing_rule.hpp"
#include "omnidwa/local_map.hpp"
#include "omnidwa/observed_space.hpp"
#include "omnidwa/supervisor.hpp"
#include "omnidwa/tracking.hpp"
#include "omnidwa/unknown_obstacles.hpp"

namespace omnidwa {

template <class V>
void describe(UnknownObstacleParams& c, V& v) {
  using config::Range;
  v.number("range_min_m", c.range_min_m, Range::non_negative(), "m", "range of interest from the sensor origin: nearest");
  v.number("range_max_m", c.range_max_m, Range::positive_at_most(1e3), "m", "... farthest (>= range_min_m)");
  v.number("voxel_size_m", c.voxel_size_m, Range::in(1e-3, 10.0), "m", "O_u voxel edge");
  v.number("static_detection_threshold_m", c.static_detection_threshold_m, Range::non_negative(), "m",
           "closer than this to O_obs = a known obstacle, dropped");
  v.number("ttl_s", c.ttl_s, Range::positive_at_most(1e5), "s", "a voxel not re-observed this long is removed");
  v.integer("max_voxels", c.max_voxels, Range::in(1, 1e7), "", "capacity of O_u");
  v.choice("memory", c.memory, {{"ttl", ObstacleMemory::Ttl}, {"raycast", ObstacleMemory::Raycast}},
           "ttl: a voxel lives ttl_s after its last observation (the paper); raycast: kept until seen through or out of the local box");
  v.number("local_box_half_extent_m", c.local_box_half_extent_m, Range::positive_at_most(1e3), "m",
           "raycast: voxels farther than this from the vehicle on any world axis are forgotten");
  v.number("clear_margin_m", c.clear_margin_m, Range::non_negative(), "m",
           "raycast: a pixel clears a voxel only if its depth exceeds the voxel's far corner by this");
  v.number("clear_margin_per_m2", c.clear_margin_per_m2, Range::non_negative(), "1/m",
           "raycast: ... plus this times depth^2 (depth noise)");
  v.integer("confirm_frames", c.confirm_frames, Range::in(1, 1000), "",
            "phantom rejection: a voxel enters O_u once this many depth frames observed it (1 = the paper)");
  v.number("confirm_window_s", c.confirm_window_s, Range::positive_at_most(1e5), "s",
           "phantom rejection: a candidate not confirmed within this long after its first observation is dropped");
}

template <class V>
void describe(ThreatTrackerParams& c, V& v) {
  using config::Range;
  v.number("gate_chi2", c.gate_chi2, Range::positive(), "", "Mahalanobis gate (chi-square 3 DoF)");
  v.number("spawn_gate_chi2", c.spawn_gate_chi2, Range::any(), "",
           "no new track within this squared Mahalanobis distance of a confirmed one (>= gate_chi2)");
  v.integer("confirm_hits", c.confirm_hits, Range::in(1, 1e6), "", "confirmed after this many consecutive hits");
  v.integer("max_misses", c.max_misses, Range::in(0, 1e6), "", "a confirmed track is deleted after more misses than this");
  v.number("speed_threshold_mps", c.speed_threshold_mps, Range::non_negative(), "m/s", "only tracks faster than this are threats");
  v.number("q_m2ps3", c.q_m2ps3, Range::non_negative(), "m^2/s^3", "process noise (white acceleration PSD)");
  v.number("sigma_m", c.sigma_m, Range::positive(), "m", "measurement noise std dev per axis");
  v.number("initial_velocity_std_mps", c.initial_velocity_std_mps, Range::positive(), "m/s", "velocity std dev of a new track");
  v.number("max_threat_age_s", c.max_threat_age_s, Range::non_negative(), "s", "threats skip tracks not updated for this long");
  v.integer("max_tracks", c.max_tracks, Range::in(1, 1e5), "", "clusters beyond this many tracks start none");
}

template <class V>
void describe(EvasionParams& c, V& v) {
  using config::Range;
  v.number("t_cpa_threshold_s", c.t_cpa_threshold_s, Range::non_negative(), "s", "risk only if 0 <= t_cpa <= this");
  v.number("safety_margin_m", c.safety_margin_m, Range::non_negative(), "m", "added to r_bounding + r_obstacle");
  v.angle_deg("candidate_step_deg", c.candidate_step_rad, Range::at_least(0.1), "rotation step of the candidates (<= 360)");
  v.number("evasion_speed_mps", c.evasion_speed_mps, Range::positive(), "m/s", "speed cap of the manoeuvre");
  v.number("evasion_duration_s", c.evasion_duration_s, Range::positive_at_most(60.0), "s", "duration of the manoeuvre");
  v.flag("through_cpa", c.through_cpa,
         "beyond the paper: the manoeuvre lasts until cpa_margin_s past the threat's CPA (within evasion_duration_s .. "
         "max_duration_s); false = the fixed evasion_duration_s");
  v.number("cpa_margin_s", c.cpa_margin_s, Range::in(0.0, 10.0), "s", "through_cpa: how long past the CPA");
  v.number("max_duration_s", c.max_duration_s, Range::positive_at_most(60.0), "s", "through_cpa: the longest manoeuvre");
  v.number("sample_dt_s", c.sample_dt_s, Range::in(1e-3, 1.0), "s", "collision-check sampling of the manoeuvre");
  v.flag("check_braking", c.check_braking, "also check the braking that must follow the manoeuvre");
  v.number("braking_latency_s", c.braking_latency_s, Range::in(0.0, 10.0), "s",
           "the braking check first travels this long at the final velocity (cycle + command latency)");
  v.choice("choice", c.choice, {{"first", EvasionChoice::First}, {"farthest", EvasionChoice::Farthest}},
           "which free candidate is flown: first in order (the paper) or farthest from the threat's predicted motion");
  v.flag("partial_fallback", c.partial_fallback,
         "beyond the paper: all candidates blocked -> the cut-short manoeuvre that keeps farthest from the threat");
  v.number("min_relative_speed_mps", c.min_relative_speed_mps, Range::positive(), "m/s", "below: t_cpa = 0");
  v.number("min_speed_mps", c.min_speed_mps, Range::positive(), "m/s", "|v_msg| below: the threat counts as not moving");
  v.number("parallel_sin_tolerance", c.parallel_sin_tolerance, Range::positive(), "", "sin(angle(axis, r)) below: head-on fallback");
}

template <class V>
void describe(SupervisorParams& c, V& v) {
  using config::Range;
  v.number("stall_time_s", c.stall_time_s, Range::positive_at_most(1e5), "s", "Stalled if progress grew less than stall_progress_m within this");
  v.number("stall_progress_m", c.stall_progress_m, Range::non_negative(), "m", "... see stall_time_s");
  v.number("evasion_min_duration_s", c.evasion_min_duration_s, Range::non_negative(), "s",
           "an evasion may end early once no threat is at risk, not before this");
  v.number("evasion_lookahead_s", c.evasion_lookahead_s, Range::non_negative(), "s",
           "the Evade command at t is the manoeuvre velocity at t + this");
  v.flag("threat_memory", c.threat_memory,
         "beyond the paper: keep reported threats (predicted) until seen gone or out of the local box; "
         "a second evasion may not undo the first");
  v.group("memory", c.memory, "threat memory (with threat_memory)");
}

template <class V>
void describe(ThreatMemoryParams& c, V& v) {
  using config::Range;
  v.number("local_box_half_extent_m", c.local_box_half_extent_m, Range::positive_at_most(1e3), "m",
           "a threat predicted farther than this from the vehicle on any axis is dropped");
  v.number("point_spacing_m", c.point_spacing_m, Range::in(1e-3, 10.0), "m", "spacing of the avoidance volume's points");
  v.number("volume_margin_m", c.volume_margin_m, Range::non_negative(), "m", "added to the threat's radius");
  v.number("gone_margin_m", c.gone_margin_m, Range::non_negative(), "m",
           "a pixel must see this far past the threat's far side to call it gone");
}

template <class V>
void describe(ObservedSpaceParams& c, V& v) {
  using config::Range;
  v.integer("max_frames", c.max_frames, Range::in(1, 1000), "", "braking rule: depth frames kept");
  v.number("max_age_s", c.max_age_s, Range::positive(), "s", "braking rule: a frame older than this is dropped");
}

template <class V>
void describe(FacingParams& c, V& v) {
  using config::Range;
  v.choice("rule", c.rule, {{"paper", FacingRule::Paper}, {"relevant", FacingRule::Relevant}},
           "paper: eqs. 7-9 over all of O_u; relevant: only O_u points ahead or within braking distance");
  v.number("braking_margin_m", c.braking_margin_m, Range::non_negative(), "m", "relevant: added to the braking distance");
  v.angle_deg("cone_half_angle_deg", c.cone_half_angle_rad, Range{0.0, 90.0, true, false},
              "relevant: half-angle of the cone around the look-ahead direction that counts as ahead (90 = the half-space)");
  v.choice("axis", c.axis, {{"lookahead", FacingAxis::Lookahead}, {"path", FacingAxis::Path}},
           "relevant: the ahead cone's axis: towards the look-ahead point, or the path orientation's forward axis");
  v.flag("braking_along_motion", c.braking_along_motion,
         "relevant: the braking-distance test only counts points within the cone around the direction of motion");
}

//! The local map's settings; keys as in a scenario's `map:` block (which also holds the static
//! map build's, io::StaticMapParams).
template <class V>
void describe(LocalMapParams& c, V& v) {
  using config::Range;
  v.number("local_radius_m", c.radius_m, Range::positive_at_most(1e3), "m", "local map radius");
  v.number("local_refresh_m", c.refresh_distance_m, Range::non_negative(), "m", "rebuild after this much motion (< local_radius_m)");
  v.choice("backend", c.backend, {{"distance-field", StaticBackend::DistanceField}, {"kdtree", StaticBackend::KdTree}},
           "static distance queries: distance-field or kdtree (paper-faithful); identical decisions");
  v.number("field_cell_m", c.field_cell_m, Range::in(1e-3, 10.0), "m", "distance-field cell edge");
  v.number("field_half_extent_m", c.field_half_extent_m, Range::in(0.0, 100.0), "m", "distance-field box half-extent (0 = local_radius_m)");
  v.flag("background", c.background, "rebuild the local map in a background thread");
  v.number("background_slack_m", c.background_slack_m, c.background ? Range::non_negative() : Range::none(), "m",
           "background: motion beyond local_refresh_m before update() waits for the rebuild");
}

}  // namespace omnidwa
