// omnidwa_sim: omnidwa's simulator as a ROS 1 node (docs/ros.md), so the whole loop runs
// through ROS without Gazebo. It owns simulated time: it steps the physics at the scenario's
// fixed rate and publishes /clock (run the other nodes with /use_sim_time true). In lockstep
// (~lockstep, the default) each planning cycle waits for the command stamped with that cycle's
// odometry, so a flight does not depend on machine load and flies what `omnidwa run` flies.
// C++17; omnidwa only through omnidwa_ros/bridge.hpp.
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <std_srvs/Empty.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include "omnidwa_ros/PlannerStatus.h"
#include "omnidwa_ros/SimStatus.h"
#include "omnidwa_ros/ThreatArray.h"
#include "omnidwa_ros/bridge.hpp"

namespace omnidwa_ros {
namespace {
geometry_msgs::Point point(const Vec3d& a) {
  geometry_msgs::Point p;
  p.x = a[0], p.y = a[1], p.z = a[2];
  return p;
}
geometry_msgs::Quaternion quat(const QuatD& q) {
  geometry_msgs::Quaternion m;
  m.w = q.w, m.x = q.x, m.y = q.y, m.z = q.z;
  return m;
}
ros::Time stamp_of(double t) { return ros::Time(t); }
}  // namespace

class SimNode {
 public:
  SimNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : nh_(nh), pnh_(pnh) {
    std::string scenario, cache_dir;
    std::vector<std::string> overrides;
    if (!pnh_.getParam("scenario", scenario)) throw std::runtime_error("parameter ~scenario (the scenario YAML) is required");
    pnh_.getParam("overrides", overrides);
    pnh_.param<std::string>("cache_dir", cache_dir, "");
    int seed = -1;
    pnh_.param("seed", seed, -1);
    pnh_.param<std::string>("world_frame", world_frame_, "world");
    pnh_.param<std::string>("body_frame", body_frame_, "base_link");
    pnh_.param<std::string>("camera_frame", camera_frame_, "camera_optical");
    pnh_.param("lockstep", lockstep_, true);
    pnh_.param("lockstep_timeout_s", lockstep_timeout_s_, 10.0);
    pnh_.param("real_time_factor", real_time_factor_, 0.0);
    pnh_.param("publish_path", publish_path_, true);
    pnh_.param("stop_at_goal", stop_at_goal_, true);
    pnh_.param("exit_at_end", exit_at_end_, false);
    pnh_.param("wait_for_start", wait_for_start_, false);
    sim_ = std::make_unique<SimBridge>(scenario, overrides, cache_dir, seed);

    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odometry", 20);
    path_pub_ = nh_.advertise<nav_msgs::Path>("path", 1, true);  // latched
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("cloud", 4);
    threat_pub_ = nh_.advertise<omnidwa_ros::ThreatArray>("threats", 10);
    status_pub_ = nh_.advertise<omnidwa_ros::SimStatus>("sim_status", 10);
    world_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("world", 1, true);  // latched
    moving_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("moving", 4);
    cmd_sub_ = nh_.subscribe("cmd_twist", 10, &SimNode::on_command, this, ros::TransportHints().tcpNoDelay());
    status_sub_ = nh_.subscribe("status", 10, &SimNode::on_planner_status, this);
    start_srv_ = pnh_.advertiseService("start", &SimNode::on_start, this);
  }

  void run() {
    publish_world();
    if (publish_path_) publish_path();
    publish_static_tf();
    // Lockstep: wait for the planner (its command publisher connected) before time 0.
    // ~wait_for_start: and for a call of ~start (a test that records a bag starts the flight
    // once its recorder listens).
    while (ros::ok() && ((lockstep_ && (cmd_sub_.getNumPublishers() == 0 || odom_pub_.getNumSubscribers() == 0)) ||
                         (wait_for_start_ && !started_))) {
      publish_clock(0.0);
      ros::spinOnce();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ROS_INFO("omnidwa_sim: scenario '%s', physics %.0f Hz, planning every %lld steps, %s", sim_->scenario_name().c_str(),
             1.0 / sim_->physics_dt_s(), static_cast<long long>(sim_->plan_every_steps()), lockstep_ ? "lockstep" : "free-running");
    const auto start = std::chrono::steady_clock::now();
    while (ros::ok() && sim_->step_index() <= sim_->max_steps()) {
      const std::int64_t step = sim_->step_index();
      const double t = sim_->time_s();
      publish_clock(t);
      const bool frame = sim_->frame_every_steps() > 0 && step % sim_->frame_every_steps() == 0;
      const bool cycle = step % sim_->plan_every_steps() == 0;
      if (frame || cycle) publish_tf(t);
      if (frame) publish_cloud(t);  // run_trial's order: the frame, then the cycle
      if (cycle) {
        if (sim_->threats_artificial()) publish_threats(t);
        publish_odometry(t);
        publish_moving(t);
        if (lockstep_) wait_for_command(t);
        publish_status(t);
        if (stop_at_goal_ && goal_reached_) {
          ROS_INFO("omnidwa_sim: the planner reports GoalReached at t=%.3f s; collisions %d", t, sim_->collided() ? 1 : 0);
          break;
        }
      }
      ros::spinOnce();
      sim_->advance();
      if (sim_->collided() && !collision_logged_) {
        collision_logged_ = true;
        ROS_ERROR("omnidwa_sim: %s", sim_->last_event().c_str());
      }
      if (real_time_factor_ > 0) {  // pace: simulated time runs at real_time_factor x wall time
        const auto due = start + std::chrono::duration<double>(sim_->time_s() / real_time_factor_);
        std::this_thread::sleep_until(due);
      }
    }
    if (sim_->step_index() > sim_->max_steps()) ROS_WARN("omnidwa_sim: simulation.timeout_s reached");
    if (exit_at_end_) {  // scripted runs: the node ends, and with it a launch that requires it
      publish_status(sim_->time_s());
      ros::spinOnce();
      return;
    }
    // Keep the final state on the topics (latched path/world) until shut down.
    while (ros::ok()) {
      publish_status(sim_->time_s());
      ros::spinOnce();
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  }

 private:
  bool on_start(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
    started_ = true;
    return true;
  }

  void on_command(const geometry_msgs::TwistStamped::ConstPtr& msg) {
    last_cmd_ = *msg;
    have_cmd_ = true;
    if (!lockstep_) apply(*msg);
  }
  void on_planner_status(const omnidwa_ros::PlannerStatus::ConstPtr& s) {
    last_status_stamp_ = s->header.stamp;
    if (s->state == "goal_reached") goal_reached_ = true;
  }

  void apply(const geometry_msgs::TwistStamped& m) {
    const TwistD t{{m.twist.linear.x, m.twist.linear.y, m.twist.linear.z}, {m.twist.angular.x, m.twist.angular.y, m.twist.angular.z}};
    if (!sim_->set_command(t)) ROS_WARN_THROTTLE(1.0, "omnidwa_sim: refused a non-finite command");
  }

  void wait_for_command(double t) {
    const ros::Time want = stamp_of(t);
    const auto t0 = std::chrono::steady_clock::now();
    auto last_resend = t0;
    while (ros::ok()) {
      ros::spinOnce();
      // The cycle's command and then its status (published in that order): the goal check
      // below sees the cycle's own state, as run_trial's loop does.
      if (have_cmd_ && last_cmd_.header.stamp == want && last_status_stamp_ >= want) {
        apply(last_cmd_);
        return;
      }
      const auto now = std::chrono::steady_clock::now();
      if (now - t0 > std::chrono::duration<double>(lockstep_timeout_s_)) {
        ++lockstep_timeouts_;
        ROS_WARN("omnidwa_sim: no command for the odometry at t=%.3f within %.1f s (~lockstep_timeout_s): keeping the last one", t,
                 lockstep_timeout_s_);
        return;
      }
      if (now - last_resend > std::chrono::seconds(1)) {  // a planner that came up late
        last_resend = now;
        publish_odometry(t);
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }

  void publish_clock(double t) {
    rosgraph_msgs::Clock c;
    c.clock = stamp_of(t);
    clock_pub_.publish(c);
  }

  void publish_odometry(double t) {
    nav_msgs::Odometry o;
    o.header.stamp = stamp_of(t);
    o.header.frame_id = world_frame_;
    o.child_frame_id = body_frame_;
    const PoseD p = sim_->pose();
    o.pose.pose.position = point(p.p_W);
    o.pose.pose.orientation = quat(p.q_W_B);
    const TwistD tw = sim_->twist_B();  // in the body frame (child_frame_id), ROS's convention
    o.twist.twist.linear.x = tw.v_B[0], o.twist.twist.linear.y = tw.v_B[1], o.twist.twist.linear.z = tw.v_B[2];
    o.twist.twist.angular.x = tw.omega_B[0], o.twist.twist.angular.y = tw.omega_B[1], o.twist.twist.angular.z = tw.omega_B[2];
    odom_pub_.publish(o);
  }

  void publish_tf(double t) {
    geometry_msgs::TransformStamped T;
    T.header.stamp = stamp_of(t);
    T.header.frame_id = world_frame_;
    T.child_frame_id = body_frame_;
    const PoseD p = sim_->pose();
    T.transform.translation.x = p.p_W[0], T.transform.translation.y = p.p_W[1], T.transform.translation.z = p.p_W[2];
    T.transform.rotation = quat(p.q_W_B);
    tf_.sendTransform(T);
  }

  void publish_static_tf() {
    geometry_msgs::TransformStamped T;
    T.header.stamp = stamp_of(0.0);
    T.header.frame_id = body_frame_;
    T.child_frame_id = camera_frame_;
    const PoseD c = sim_->T_B_C();
    T.transform.translation.x = c.p_W[0], T.transform.translation.y = c.p_W[1], T.transform.translation.z = c.p_W[2];
    T.transform.rotation = quat(c.q_W_B);
    static_tf_.sendTransform(T);
  }

  void publish_cloud(double t) {
    const std::vector<Vec3d> pts = sim_->capture_points_C();
    sensor_msgs::PointCloud2 c;
    c.header.stamp = stamp_of(t);
    c.header.frame_id = camera_frame_;
    sensor_msgs::PointCloud2Modifier mod(c);
    mod.setPointCloud2FieldsByString(1, "xyz");
    mod.resize(pts.size());
    c.height = 1;
    c.width = static_cast<uint32_t>(pts.size());
    c.is_dense = true;
    sensor_msgs::PointCloud2Iterator<float> x(c, "x"), y(c, "y"), z(c, "z");
    for (const auto& p : pts) {
      *x = static_cast<float>(p[0]), *y = static_cast<float>(p[1]), *z = static_cast<float>(p[2]);
      ++x, ++y, ++z;
    }
    cloud_pub_.publish(c);
  }

  void publish_threats(double t) {
    omnidwa_ros::ThreatArray a;
    a.header.stamp = stamp_of(t);
    a.header.frame_id = world_frame_;
    for (const auto& m : sim_->artificial_threats()) {
      omnidwa_ros::Threat th;
      th.id = m.id;
      th.stamp = stamp_of(m.stamp_s);
      th.position = point(m.p_W);
      th.velocity.x = m.v_W[0], th.velocity.y = m.v_W[1], th.velocity.z = m.v_W[2];
      th.radius = m.radius_m;
      a.threats.push_back(th);
    }
    threat_pub_.publish(a);
  }

  void publish_status(double t) {
    omnidwa_ros::SimStatus s;
    s.header.stamp = stamp_of(t);
    s.header.frame_id = world_frame_;
    s.clearance = sim_->clearance_since_last_m();
    s.min_clearance = sim_->min_clearance_m();
    s.collisions = sim_->collided() ? 1 : 0;
    s.lockstep_timeouts = lockstep_timeouts_;
    s.distance = sim_->distance_m();
    s.last_event = sim_->last_event();
    status_pub_.publish(s);
  }

  void publish_path() {
    nav_msgs::Path p;
    p.header.stamp = stamp_of(0.0);
    p.header.frame_id = world_frame_;
    for (const auto& w : sim_->path()) {
      geometry_msgs::PoseStamped ps;
      ps.header = p.header;
      ps.pose.position = point(w.p_W);
      ps.pose.orientation = quat(w.q_W_B);
      p.poses.push_back(ps);
    }
    path_pub_.publish(p);
  }

  void publish_world() {
    visualization_msgs::MarkerArray arr;
    int id = 0;
    for (bool known : {true, false}) {
      visualization_msgs::Marker m;
      m.header.frame_id = world_frame_;
      m.ns = known ? "known" : "unknown";
      m.id = id++;
      m.type = visualization_msgs::Marker::TRIANGLE_LIST;
      m.pose.orientation.w = 1.0;
      m.scale.x = m.scale.y = m.scale.z = 1.0;
      m.color.r = known ? 0.55f : 0.8f, m.color.g = known ? 0.55f : 0.4f, m.color.b = known ? 0.6f : 0.2f, m.color.a = 0.35f;
      for (const auto& v : sim_->world_triangles_W(known)) m.points.push_back(point(v));
      if (!m.points.empty()) arr.markers.push_back(m);
    }
    world_pub_.publish(arr);
  }

  void publish_moving(double t) {
    visualization_msgs::MarkerArray arr;
    int id = 0;
    for (const auto& o : sim_->moving_obstacles()) {
      visualization_msgs::Marker m;
      m.header.frame_id = world_frame_;
      m.header.stamp = stamp_of(t);
      m.ns = "moving";
      m.id = id++;
      m.type = o.radius_m > 0 ? visualization_msgs::Marker::SPHERE : visualization_msgs::Marker::CUBE;
      m.pose.position = point(o.p_W);
      m.pose.orientation.w = 1.0;
      if (o.radius_m > 0) m.scale.x = m.scale.y = m.scale.z = 2 * o.radius_m;
      else m.scale.x = o.size_m[0], m.scale.y = o.size_m[1], m.scale.z = o.size_m[2];
      m.color.r = 1.0f, m.color.a = 0.9f;
      arr.markers.push_back(m);
    }
    if (!arr.markers.empty()) moving_pub_.publish(arr);
  }

  ros::NodeHandle nh_, pnh_;
  std::unique_ptr<SimBridge> sim_;
  ros::Publisher clock_pub_, odom_pub_, path_pub_, cloud_pub_, threat_pub_, status_pub_, world_pub_, moving_pub_;
  ros::Subscriber cmd_sub_, status_sub_;
  ros::ServiceServer start_srv_;
  bool wait_for_start_ = false, started_ = false;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  std::string world_frame_, body_frame_, camera_frame_;
  bool lockstep_ = true, publish_path_ = true, stop_at_goal_ = true, goal_reached_ = false, collision_logged_ = false;
  bool exit_at_end_ = false;
  double lockstep_timeout_s_ = 10.0, real_time_factor_ = 0.0;
  geometry_msgs::TwistStamped last_cmd_;
  bool have_cmd_ = false;
  ros::Time last_status_stamp_;
  uint32_t lockstep_timeouts_ = 0;
};

}  // namespace omnidwa_ros

int main(int argc, char** argv) {
  ros::init(argc, argv, "omnidwa_sim");
  ros::NodeHandle nh, pnh("~");
  try {
    omnidwa_ros::SimNode node(nh, pnh);
    node.run();
  } catch (const std::exception& e) {
    ROS_FATAL("omnidwa_sim: %s", e.what());
    return 1;
  }
  return 0;
}
