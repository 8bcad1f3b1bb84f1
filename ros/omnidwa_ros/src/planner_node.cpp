// omnidwa_planner: the 6D-DWA autonomy stack as a ROS 1 node (docs/ros.md). C++17 (ROS 1's
// headers are not C++20): it sees omnidwa only through omnidwa_ros/bridge.hpp. One thread
// (ros::spin): every callback, the cycle and dynamic_reconfigure run in turn.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <boost/thread/recursive_mutex.hpp>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <std_srvs/Empty.h>
#include <std_srvs/SetBool.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include "omnidwa_ros/PlannerStatus.h"
#include "omnidwa_ros/SetPath.h"
#include "omnidwa_ros/ThreatArray.h"
#include "omnidwa_ros/WeightsConfig.h"
#include "omnidwa_ros/bridge.hpp"

namespace omnidwa_ros {
namespace {

Vec3d rotate(const QuatD& q, const Vec3d& v) {
  // v' = q v q* (Hamilton, unit q)
  const double tx = 2 * (q.y * v[2] - q.z * v[1]), ty = 2 * (q.z * v[0] - q.x * v[2]), tz = 2 * (q.x * v[1] - q.y * v[0]);
  return {v[0] + q.w * tx + (q.y * tz - q.z * ty), v[1] + q.w * ty + (q.z * tx - q.x * tz),
          v[2] + q.w * tz + (q.x * ty - q.y * tx)};
}
QuatD conj(const QuatD& q) { return {q.w, -q.x, -q.y, -q.z}; }
PoseD to_pose(const geometry_msgs::Pose& p) {
  return {{p.position.x, p.position.y, p.position.z}, {p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z}};
}
geometry_msgs::Point point(const Vec3d& a) {
  geometry_msgs::Point p;
  p.x = a[0];
  p.y = a[1];
  p.z = a[2];
  return p;
}
std_msgs::ColorRGBA rgba(float r, float g, float b, float a) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

}  // namespace

class PlannerNode {
 public:
  PlannerNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : nh_(nh), pnh_(pnh), tf_listener_(tf_) {
    PlannerSettings s;
    if (!pnh_.getParam("scenario", s.scenario_file))
      throw std::runtime_error("parameter ~scenario (the scenario YAML: vehicle, planner, weights, perception, evasion) is required");
    pnh_.getParam("overrides", s.overrides);
    pnh_.param<std::string>("cache_dir", s.cache_dir, "");
    pnh_.param<std::string>("log_file", s.log_file, "");
    int seed = -1, marker_rollouts = 30;
    pnh_.param("seed", seed, -1);
    pnh_.param("marker_rollouts", marker_rollouts, 30);
    s.seed = seed;
    s.marker_rollouts = marker_rollouts;
    pnh_.param<std::string>("world_frame", world_frame_, "world");
    pnh_.param<std::string>("body_frame", body_frame_, "base_link");
    pnh_.param("odom_twist_in_world", odom_twist_in_world_, false);
    std::string trigger;
    pnh_.param<std::string>("cycle_trigger", trigger, "timer");
    if (trigger != "timer" && trigger != "odometry")
      throw std::runtime_error("parameter ~cycle_trigger must be 'timer' or 'odometry', got '" + trigger + "'");
    trigger_on_odometry_ = trigger == "odometry";
    pnh_.param("odom_timeout_s", odom_timeout_s_, 0.5);
    pnh_.param("cloud_max_age_s", cloud_max_age_s_, 0.5);
    pnh_.param("drop_nan_points", drop_nan_points_, false);
    pnh_.param("sync_threats", sync_threats_, false);
    pnh_.param("publish_markers", publish_markers_, true);
    bool use_scenario_path = false;
    pnh_.param("use_scenario_path", use_scenario_path, false);
    for (double v : {odom_timeout_s_, cloud_max_age_s_})
      if (!(std::isfinite(v) && v > 0)) throw std::runtime_error("~odom_timeout_s and ~cloud_max_age_s must be > 0");

    bridge_ = std::make_unique<PlannerBridge>(s);
    period_s_ = bridge_->period_s();
    term_names_ = bridge_->cost_term_names();
    if (use_scenario_path) (void)bridge_->set_path(bridge_->scenario_path());

    cmd_pub_ = nh_.advertise<geometry_msgs::TwistStamped>("cmd_twist", 10);
    status_pub_ = nh_.advertise<omnidwa_ros::PlannerStatus>("status", 10);
    marker_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 2);
    odom_sub_ = nh_.subscribe("odometry", 20, &PlannerNode::on_odometry, this, ros::TransportHints().tcpNoDelay());
    path_sub_ = nh_.subscribe("path", 2, &PlannerNode::on_path, this);
    if (bridge_->camera()) cloud_sub_ = nh_.subscribe("cloud", 4, &PlannerNode::on_cloud, this);
    if (bridge_->threats_artificial())
      threat_sub_ = nh_.subscribe("threats", 10, &PlannerNode::on_threats, this, ros::TransportHints().tcpNoDelay());
    reset_srv_ = pnh_.advertiseService("reset", &PlannerNode::on_reset, this);
    pause_srv_ = pnh_.advertiseService("pause", &PlannerNode::on_pause, this);
    path_srv_ = pnh_.advertiseService("set_path", &PlannerNode::on_set_path, this);

    reconfigure_ = std::make_unique<dynamic_reconfigure::Server<WeightsConfig>>(reconfigure_mutex_, pnh_);
    WeightsConfig cfg;
    write_weights(cfg);
    reconfigure_->updateConfig(cfg);
    reconfigure_->setCallback([this](WeightsConfig& c, uint32_t) { on_reconfigure(c); });

    timer_ = nh_.createTimer(ros::Duration(period_s_), &PlannerNode::on_timer, this);
    ROS_INFO("omnidwa_planner: scenario '%s', period %.3f s, cycle on %s, camera %s, threats %s", bridge_->scenario_name().c_str(),
             period_s_, trigger.c_str(), bridge_->camera() ? "on" : "off", bridge_->threats_artificial() ? "topic" : "off");
  }

 private:
  // ---- boundary faults: each has a key; logged once when it starts (or its text changes)
  // and once when it clears.
  void set_fault(const std::string& key, const std::string& why) {
    auto it = faults_.find(key);
    if (it == faults_.end() || it->second != why) ROS_WARN("omnidwa_planner: %s -> brake", why.c_str());
    faults_[key] = why;
  }
  void clear_fault(const std::string& key) {
    auto it = faults_.find(key);
    if (it == faults_.end()) return;
    ROS_INFO("omnidwa_planner: recovered from '%s'", it->second.c_str());
    faults_.erase(it);
  }

  void on_odometry(const nav_msgs::Odometry::ConstPtr& msg) {
    const double t = msg->header.stamp.toSec();
    // The watchdog's time of this odometry: its receipt, or its stamp when that is later
    // (simulated time: this node's /clock may lag the simulator's stamps, by more than the
    // timeout on a loaded machine, and a lagging clock must not make fresh odometry look old),
    // but at most kMaxStampLead_s ahead (a stamp far in the future cannot silence the watchdog
    // for longer than that).
    const ros::Time rx = ros::Time::now();
    ros::Time when = rx;
    if (msg->header.stamp > rx) when = std::min(msg->header.stamp, rx + ros::Duration(kMaxStampLead_s));
    last_odom_rx_ = std::max(last_odom_rx_, when);
    odom_received_ = true;
    clear_fault("odometry_timeout");
    PoseD T = to_pose(msg->pose.pose);
    TwistD tw{{msg->twist.twist.linear.x, msg->twist.twist.linear.y, msg->twist.twist.linear.z},
              {msg->twist.twist.angular.x, msg->twist.twist.angular.y, msg->twist.twist.angular.z}};
    std::string why = odometry_problem(T, tw);
    if (why.empty() && !msg->header.frame_id.empty() && msg->header.frame_id != world_frame_)
      why = "odometry: pose in frame '" + msg->header.frame_id + "', expected '" + world_frame_ + "' (~world_frame)";
    if (!why.empty()) {
      odom_valid_ = false;
      set_fault("odometry", why);
      publish_brake(msg->header.stamp, why);  // at once, not at the next cycle
      return;
    }
    clear_fault("odometry");
    if (odom_twist_in_world_) {  // the planner wants the body twist
      const QuatD qi = conj(T.q_W_B);
      tw.v_B = rotate(qi, tw.v_B);
      tw.omega_B = rotate(qi, tw.omega_B);
    }
    odom_pose_ = T;
    odom_twist_ = tw;
    odom_stamp_ = msg->header.stamp;
    odom_valid_ = true;
    if (trigger_on_odometry_ && t >= next_cycle_s_ - 1e-6) {
      pending_cycle_ = true;
      try_cycle();
    }
  }

  void try_cycle() {
    if (!pending_cycle_) return;
    // sync_threats: the cycle at t waits for the threat set sent at t (a simulator in lockstep
    // sends both), so the threats it plans with do not depend on arrival order.
    if (sync_threats_ && bridge_->threats_artificial() && last_threat_set_s_ < odom_stamp_.toSec() - 1e-6) return;
    pending_cycle_ = false;
    next_cycle_s_ = odom_stamp_.toSec() + period_s_;
    cycle(odom_stamp_);
  }

  void on_timer(const ros::TimerEvent& e) {
    // The tick's own time (not now(), which a loaded machine reaches later): the watchdog's
    // decision and the brake's stamp are in ROS (simulated) time only.
    const ros::Time now = e.current_expected;
    if (now.isZero()) return;  // sim time not started
    if (!odom_received_ || (now - last_odom_rx_).toSec() > odom_timeout_s_) {
      const std::string why = odom_received_ ? "odometry: none for " + std::to_string((now - last_odom_rx_).toSec()) +
                                                   " s (> ~odom_timeout_s " + std::to_string(odom_timeout_s_) + ")"
                                             : "odometry: none received yet";
      // One warning per occurrence, not one per cycle with a growing number in it.
      if (!faults_.count("odometry_timeout")) set_fault("odometry_timeout", why);
      odom_valid_ = false;
      publish_brake(now, faults_["odometry_timeout"]);
      return;
    }
    if (!trigger_on_odometry_ && odom_valid_) cycle(odom_stamp_);
  }

  void on_path(const nav_msgs::Path::ConstPtr& msg) { apply_path(*msg); }

  std::string apply_path(const nav_msgs::Path& msg) {
    std::vector<PoseD> poses;
    for (const auto& p : msg.poses) poses.push_back(to_pose(p.pose));
    std::string why;
    if (!msg.header.frame_id.empty() && msg.header.frame_id != world_frame_)
      why = "path: in frame '" + msg.header.frame_id + "', expected '" + world_frame_ + "' (~world_frame)";
    if (why.empty()) why = bridge_->set_path(poses);
    if (!why.empty()) {
      // A bad path replaces the old one: the vehicle brakes and hovers until a good one comes.
      bridge_->clear_path();
      set_fault("path", why);
      return why;
    }
    clear_fault("path");
    return "";
  }

  void on_cloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
    const ros::Time now = ros::Time::now();
    const double age = (now - msg->header.stamp).toSec();
    if (age > cloud_max_age_s_) {
      ROS_WARN_THROTTLE(5.0, "omnidwa_planner: dropped a cloud %.3f s old (> ~cloud_max_age_s %.3f)", age, cloud_max_age_s_);
      return;
    }
    geometry_msgs::TransformStamped T;
    try {
      T = tf_.lookupTransform(world_frame_, msg->header.frame_id, msg->header.stamp, ros::Duration(0.05));
    } catch (const tf2::TransformException& e) {
      set_fault("cloud", "cloud: no transform from frame '" + msg->header.frame_id + "' to '" + world_frame_ + "' at its stamp (" +
                             e.what() + ")");
      return;
    }
    std::vector<Vec3d> pts;
    pts.reserve(msg->width * msg->height);
    try {
      for (sensor_msgs::PointCloud2ConstIterator<float> x(*msg, "x"), y(*msg, "y"), z(*msg, "z"); x != x.end(); ++x, ++y, ++z)
        pts.push_back({*x, *y, *z});
    } catch (const std::exception& e) {
      set_fault("cloud", std::string("cloud: cannot read x, y, z as float32 (") + e.what() + ")");
      return;
    }
    if (drop_nan_points_) {
      pts.erase(std::remove_if(pts.begin(), pts.end(),
                               [](const Vec3d& p) { return !(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])); }),
                pts.end());
    } else if (std::string why = cloud_problem(pts); !why.empty()) {
      set_fault("cloud", why + " (~drop_nan_points: false)");
      return;
    }
    clear_fault("cloud");
    const auto& tr = T.transform.translation;
    const auto& r = T.transform.rotation;
    const QuatD q{r.w, r.x, r.y, r.z};
    const Vec3d o{tr.x, tr.y, tr.z};
    for (auto& p : pts) {
      const Vec3d w = rotate(q, p);
      p = {w[0] + o[0], w[1] + o[1], w[2] + o[2]};
    }
    bridge_->on_cloud(msg->header.stamp.toSec(), pts, o);
  }

  void on_threats(const omnidwa_ros::ThreatArray::ConstPtr& msg) {
    if (!msg->header.frame_id.empty() && msg->header.frame_id != world_frame_) {
      set_fault("threats", "threats: in frame '" + msg->header.frame_id + "', expected '" + world_frame_ + "'");
      return;
    }
    clear_fault("threats");
    std::vector<ThreatD> t;
    for (const auto& m : msg->threats)
      t.push_back({m.id, m.stamp.toSec(), {m.position.x, m.position.y, m.position.z}, {m.velocity.x, m.velocity.y, m.velocity.z}, m.radius});
    bridge_->on_threats(t);  // invalid messages are skipped and counted by the supervisor
    last_threat_set_s_ = std::max(last_threat_set_s_, msg->header.stamp.toSec());
    try_cycle();
  }

  bool on_reset(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
    bridge_->reset();
    next_cycle_s_ = -std::numeric_limits<double>::infinity();
    ROS_INFO("omnidwa_planner: reset");
    return true;
  }
  bool on_pause(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
    paused_ = req.data;
    res.success = true;
    res.message = paused_ ? "paused: hovering (zero twist)" : "resumed";
    ROS_INFO("omnidwa_planner: %s", res.message.c_str());
    return true;
  }
  bool on_set_path(omnidwa_ros::SetPath::Request& req, omnidwa_ros::SetPath::Response& res) {
    res.message = apply_path(req.path);
    res.success = res.message.empty();
    return true;
  }

  void write_weights(WeightsConfig& c) const {
    const Weights s = bridge_->weights(false), a = bridge_->weights(true);
    c.standard_goal = s[0], c.standard_path = s[1], c.standard_head = s[2], c.standard_look = s[3], c.standard_clear = s[4],
    c.standard_face = s[5];
    c.agile_goal = a[0], c.agile_path = a[1], c.agile_head = a[2], c.agile_look = a[3], c.agile_clear = a[4], c.agile_face = a[5];
  }
  void on_reconfigure(WeightsConfig& c) {
    const Weights s{c.standard_goal, c.standard_path, c.standard_head, c.standard_look, c.standard_clear, c.standard_face};
    const Weights a{c.agile_goal, c.agile_path, c.agile_head, c.agile_look, c.agile_clear, c.agile_face};
    const std::string why = bridge_->set_weights(s, a);
    if (!why.empty()) {
      ROS_ERROR("omnidwa_planner: weights refused (kept the previous ones): %s", why.c_str());
      write_weights(c);  // the server reports the weights in use
    }
  }

  // ---- one cycle
  void publish_brake(const ros::Time& stamp, const std::string& why) {
    geometry_msgs::TwistStamped cmd;
    cmd.header.stamp = stamp;
    cmd.header.frame_id = body_frame_;
    cmd_pub_.publish(cmd);
    omnidwa_ros::PlannerStatus st;
    st.header = cmd.header;
    st.state = paused_ ? "paused" : faults_.count("odometry_timeout") && faults_.size() == 1 ? "no_odometry" : "fault";
    st.reason = why;
    st.braking = true;
    for (const auto& f : faults_) st.faults.push_back(f.second);
    status_pub_.publish(st);
  }

  void cycle(const ros::Time& stamp) {
    if (paused_) return publish_hold(stamp, "paused", "paused by ~pause: hovering (zero twist)");
    if (!faults_.empty()) return publish_brake(stamp, faults_.begin()->second);
    if (!bridge_->has_path()) return publish_hold(stamp, "no_path", "no path yet (topic path or ~set_path)");
    const CycleResult& r = bridge_->plan(stamp.toSec(), odom_pose_, odom_twist_);
    geometry_msgs::TwistStamped cmd;
    cmd.header.stamp = stamp;
    cmd.header.frame_id = body_frame_;
    cmd.twist.linear.x = r.command_B.v_B[0], cmd.twist.linear.y = r.command_B.v_B[1], cmd.twist.linear.z = r.command_B.v_B[2];
    cmd.twist.angular.x = r.command_B.omega_B[0], cmd.twist.angular.y = r.command_B.omega_B[1],
    cmd.twist.angular.z = r.command_B.omega_B[2];
    cmd_pub_.publish(cmd);
    omnidwa_ros::PlannerStatus st;
    st.header = cmd.header;
    st.state = r.state;
    st.mode = r.mode;
    st.plan_status = r.plan_status;
    st.message = r.message;
    st.command = cmd.twist;
    st.cost_terms = term_names_;
    st.costs.assign(r.costs.begin(), r.costs.end());
    st.weighted_costs.assign(r.weighted.begin(), r.weighted.end());
    st.total_cost = r.total;
    st.sampled = r.sampled, st.evaluated = r.evaluated, st.feasible = r.feasible, st.pruned = r.pruned;
    st.rejected_static = r.rejected_static, st.rejected_unknown = r.rejected_unknown;
    st.rejected_tilt = r.rejected_tilt, st.rejected_unobserved = r.rejected_unobserved;
    st.planning_time = r.planning_time_s;
    st.progress = r.progress_m;
    st.path_length = r.path_length_m;
    st.threats = r.threats;
    st.threats_at_risk = r.threats_at_risk;
    st.unknown_points = r.unknown_points;
    st.transitions = r.transitions;
    status_pub_.publish(st);
    for (const auto& t : r.transitions) ROS_INFO("omnidwa_planner: %s", t.c_str());
    if (publish_markers_) publish_markers(stamp);
  }

  void publish_hold(const ros::Time& stamp, const std::string& state, const std::string& why) {
    geometry_msgs::TwistStamped cmd;
    cmd.header.stamp = stamp;
    cmd.header.frame_id = body_frame_;
    cmd_pub_.publish(cmd);
    omnidwa_ros::PlannerStatus st;
    st.header = cmd.header;
    st.state = state;
    st.reason = why;
    st.braking = true;
    status_pub_.publish(st);
  }

  // Markers of one cycle on ~markers, published whether or not anyone listens (a recorded bag
  // then always has them): the rollouts coloured by J (low green, high yellow; rejected red;
  // the chosen one blue and thick), the 10 inflated spheres, O_u, local goal and look-ahead.
  void publish_markers(const ros::Time& stamp) {
    bridge_->fill_markers(markers_);
    visualization_msgs::MarkerArray arr;
    visualization_msgs::Marker clear;
    clear.action = visualization_msgs::Marker::DELETEALL;
    arr.markers.push_back(clear);
    auto base = [&](const std::string& ns, int id, int type) {
      visualization_msgs::Marker m;
      m.header.stamp = stamp;
      m.header.frame_id = world_frame_;
      m.ns = ns;
      m.id = id;
      m.type = type;
      m.action = visualization_msgs::Marker::ADD;
      m.pose.orientation.w = 1.0;
      return m;
    };
    double jmin = std::numeric_limits<double>::infinity(), jmax = -jmin;
    for (const auto& r : markers_.rollouts)
      if (!r.rejected && std::isfinite(r.total)) jmin = std::min(jmin, r.total), jmax = std::max(jmax, r.total);
    int id = 0;
    for (const auto& r : markers_.rollouts) {
      visualization_msgs::Marker m = base(r.chosen ? "chosen" : r.rejected ? "rejected" : "rollouts", id++,
                                          visualization_msgs::Marker::LINE_STRIP);
      m.scale.x = r.chosen ? 0.05 : 0.015;
      if (r.chosen) m.color = rgba(0.1f, 0.3f, 1.0f, 1.0f);
      else if (r.rejected) m.color = rgba(1.0f, 0.0f, 0.0f, 0.6f);
      else {
        const double s = jmax > jmin ? (r.total - jmin) / (jmax - jmin) : 0.0;
        m.color = rgba(static_cast<float>(s), 1.0f, 0.0f, 0.8f);
      }
      for (const auto& p : r.p_W) m.points.push_back(point(p));
      arr.markers.push_back(m);
    }
    for (std::size_t i = 0; i < markers_.sphere_centres_W.size(); ++i) {
      visualization_msgs::Marker m = base("spheres", static_cast<int>(i), visualization_msgs::Marker::SPHERE);
      m.pose.position = point(markers_.sphere_centres_W[i]);
      m.scale.x = m.scale.y = m.scale.z = 2 * markers_.sphere_radii_m[i];
      m.color = rgba(0.6f, 0.6f, 1.0f, 0.25f);
      arr.markers.push_back(m);
    }
    if (!markers_.unknown_W.empty()) {
      visualization_msgs::Marker m = base("unknown", 0, visualization_msgs::Marker::CUBE_LIST);
      m.scale.x = m.scale.y = m.scale.z = 0.08;
      m.color = rgba(1.0f, 0.5f, 0.0f, 0.9f);
      for (const auto& p : markers_.unknown_W) m.points.push_back(point(p));
      arr.markers.push_back(m);
    }
    visualization_msgs::Marker goal = base("local_goal", 0, visualization_msgs::Marker::SPHERE);
    goal.pose.position = point(markers_.local_goal_W);
    goal.scale.x = goal.scale.y = goal.scale.z = 0.15;
    goal.color = rgba(1.0f, 0.0f, 1.0f, 1.0f);
    arr.markers.push_back(goal);
    visualization_msgs::Marker look = base("lookahead", 0, visualization_msgs::Marker::SPHERE);
    look.pose.position = point(markers_.lookahead_W);
    look.scale.x = look.scale.y = look.scale.z = 0.12;
    look.color = rgba(0.0f, 1.0f, 1.0f, 1.0f);
    arr.markers.push_back(look);
    marker_pub_.publish(arr);
  }

  ros::NodeHandle nh_, pnh_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_;
  std::unique_ptr<PlannerBridge> bridge_;
  boost::recursive_mutex reconfigure_mutex_;  // the server's; updateConfig() takes it too
  std::unique_ptr<dynamic_reconfigure::Server<WeightsConfig>> reconfigure_;
  ros::Publisher cmd_pub_, status_pub_, marker_pub_;
  ros::Subscriber odom_sub_, path_sub_, cloud_sub_, threat_sub_;
  ros::ServiceServer reset_srv_, pause_srv_, path_srv_;
  ros::Timer timer_;
  std::string world_frame_, body_frame_;
  std::vector<std::string> term_names_;
  bool odom_twist_in_world_ = false, trigger_on_odometry_ = false, drop_nan_points_ = false, sync_threats_ = false;
  bool publish_markers_ = true, paused_ = false;
  double odom_timeout_s_ = 0.5, cloud_max_age_s_ = 0.5, period_s_ = 0.1;
  static constexpr double kMaxStampLead_s = 10.0;
  std::map<std::string, std::string> faults_;
  bool odom_received_ = false, odom_valid_ = false, pending_cycle_ = false;
  ros::Time last_odom_rx_, odom_stamp_;
  PoseD odom_pose_;
  TwistD odom_twist_;
  double next_cycle_s_ = -std::numeric_limits<double>::infinity();
  double last_threat_set_s_ = -std::numeric_limits<double>::infinity();
  CycleResult markers_;
};

}  // namespace omnidwa_ros

int main(int argc, char** argv) {
  ros::init(argc, argv, "omnidwa_planner");
  ros::NodeHandle nh, pnh("~");
  try {
    omnidwa_ros::PlannerNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("omnidwa_planner: %s", e.what());
    return 1;
  }
  return 0;
}
