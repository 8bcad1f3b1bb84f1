#!/usr/bin/env python3
"""rostest node: each fault of issue 18 point 2 injected at omnidwa_planner's boundary. For
each: the node keeps running, a zero twist (brake) comes within one cycle, the status names
the reason, and good data brings the planner's own (non-zero) commands back.
The test owns /clock (simulated time) and plays the vehicle: it hovers at the path's start."""
import math
import sys
import time
import unittest

import rosgraph
import rospy
import rostest
from geometry_msgs.msg import PoseStamped, TransformStamped, TwistStamped
from nav_msgs.msg import Odometry, Path
from rosgraph_msgs.msg import Clock
from sensor_msgs import point_cloud2
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Header
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray
from std_srvs.srv import Empty, SetBool
import dynamic_reconfigure.client
from omnidwa_ros.msg import PlannerStatus
from omnidwa_ros.srv import SetPath

PERIOD = 0.2  # scenarios/default.yaml's planner.period_s
NAN = float("nan")


def is_zero(t):
    v = [t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z]
    return all(x == 0.0 for x in v)


class FaultCheck(unittest.TestCase):
    # The clock is the class's: the tests run one after the other on one simulated time.
    step = property(lambda self: type(self)._step, lambda self, v: setattr(type(self), "_step", v))
    t = property(lambda self: type(self)._t, lambda self, v: setattr(type(self), "_t", v))
    @classmethod
    def setUpClass(cls):
        cls.clock = rospy.Publisher("/clock", Clock, queue_size=10)
        cls.odom = rospy.Publisher("odometry", Odometry, queue_size=10)
        cls.path = rospy.Publisher("path", Path, queue_size=1, latch=True)
        cls.cloud = rospy.Publisher("cloud", PointCloud2, queue_size=4)
        cls.tf_static = rospy.Publisher("/tf_static", TFMessage, queue_size=1, latch=True)
        cls.cmds = {}
        cls.statuses = {}
        cls.markers = {}
        rospy.Subscriber("/omnidwa_planner/markers", MarkerArray,
                         lambda m: cls.markers.__setitem__(m.markers[-1].header.stamp.to_nsec(), m), queue_size=100)
        rospy.Subscriber("cmd_twist", TwistStamped, lambda m: cls.cmds.__setitem__(m.header.stamp.to_nsec(), m), queue_size=100)
        rospy.Subscriber("status", PlannerStatus, lambda m: cls.statuses.setdefault(m.header.stamp.to_nsec(), []).append(m),
                         queue_size=100)
        cls._t = 0.0
        cls._step = 0
        deadline = time.time() + 60
        while time.time() < deadline and (cls.odom.get_num_connections() == 0 or cls.path.get_num_connections() == 0
                                          or cls.cloud.get_num_connections() == 0):
            cls.publish_clock(0.0)
            time.sleep(0.1)
        # A camera frame for the clouds: test_cam at (1, 0, 1.5) in world, turned +90 deg about z
        cam = TransformStamped(header=Header(frame_id="world"), child_frame_id="test_cam")
        cam.transform.translation.x, cam.transform.translation.z = 1.0, 1.5
        cam.transform.rotation.z = cam.transform.rotation.w = math.sqrt(0.5)
        cls.tf_static.publish(TFMessage(transforms=[cam]))
        cls.good_path()
        # The first odometry at t = 0 (the planner's watchdog is idle until the clock starts),
        # so that the watchdog's "none received yet" brake is over before the cycles below.
        o = Odometry(header=Header(stamp=rospy.Time(0), frame_id="world"), child_frame_id="base_link")
        o.pose.pose.position.x, o.pose.pose.position.z, o.pose.pose.orientation.w = 1.0, 1.5, 1.0
        cls.odom.publish(o)
        time.sleep(0.5)

    # ---- the vehicle and the clock
    @classmethod
    def publish_clock(cls, t):
        cls.clock.publish(Clock(clock=rospy.Time.from_sec(t)))

    @classmethod
    def good_path(cls, poses=None):
        p = Path(header=Header(frame_id="world"))
        for i in range(41) if poses is None else []:
            ps = PoseStamped()
            ps.pose.position.x, ps.pose.position.y, ps.pose.position.z = 1.0 + 0.1 * i, 0.0, 1.5
            ps.pose.orientation.w = 1.0
            p.poses.append(ps)
        for (x, y, z, w) in poses or []:
            ps = PoseStamped()
            ps.pose.position.x, ps.pose.position.y, ps.pose.position.z = x, y, z
            ps.pose.orientation.w = w
            p.poses.append(ps)
        cls.path.publish(p)
        time.sleep(0.3)  # the path before the next cycle

    def odometry(self, x=1.0, vx=0.0, qw=1.0):
        o = Odometry(header=Header(stamp=rospy.Time.from_sec(self.t), frame_id="world"), child_frame_id="base_link")
        o.pose.pose.position.x, o.pose.pose.position.y, o.pose.pose.position.z = x, 0.0, 1.5
        o.pose.pose.orientation.w = qw
        o.twist.twist.linear.x = vx
        return o

    def cycle(self, odom=None, send_odom=True):
        """Advances the clock one period, sends odometry (unless told not to) and returns the
        command and statuses stamped with this cycle's time (waits up to 10 s wall)."""
        self.step += 1
        self.t = round(self.step * PERIOD, 9)
        self.publish_clock(self.t)
        if send_odom:
            odom = odom if odom is not None else self.odometry()
            odom.header.stamp = rospy.Time.from_sec(self.t)  # this cycle's
            self.odom.publish(odom)
        key = rospy.Time.from_sec(self.t).to_nsec()
        deadline = time.time() + 10
        while time.time() < deadline:
            if key in self.cmds and key in self.statuses:
                return self.cmds[key], self.statuses[key][-1]
            time.sleep(0.005)
        rospy.logerr("no command/status stamped %d: last commands %s, statuses %s", key, sorted(self.cmds)[-3:],
                     sorted(self.statuses)[-3:])
        return None, None

    def flying(self, n=2):
        """n good cycles: the planner's own, non-zero commands and no reason."""
        for _ in range(n):
            cmd, st = self.cycle()
            self.assertIsNotNone(cmd, "no command at t=%.1f" % self.t)
            self.assertFalse(is_zero(cmd.twist), "zero command in a good cycle at t=%.1f: %s %s" % (self.t, st.state, st.reason))
            self.assertEqual(st.reason, "")
            self.assertFalse(st.braking)
            self.assertIn(st.state, ("follow_path",))

    def expect_brake(self, cmd, st, reason_part):
        self.assertIsNotNone(cmd, "no command within one cycle at t=%.1f" % self.t)
        self.assertTrue(is_zero(cmd.twist), "not a brake at t=%.1f: %s" % (self.t, cmd.twist))
        self.assertTrue(st.braking)
        self.assertIn(reason_part, st.reason, "state %s, faults %s" % (st.state, list(st.faults)))
        self.assertTrue(any(reason_part in f for f in st.faults) or st.state != "fault")
        self.assertTrue(rosgraph.Master("/fault_check").lookupNode("/omnidwa_planner"), "the planner node is gone")

    def cloud_msg(self, points, frame="world"):
        """A cloud stamped now (the last cycle's time: within ~cloud_max_age_s of the next)."""
        return point_cloud2.create_cloud_xyz32(Header(stamp=rospy.Time.from_sec(self.t), frame_id=frame), points)

    # ---- the faults, in one test so that they run in this order on one clock (unittest runs
    # test_faults before test_services_and_reconfigure: alphabetical)
    def test_faults(self):
        self.flying(3)

        # NaN, infinite odometry; a non-unit quaternion: the brake comes at once (the same stamp)
        for odom, why in ((self.odometry(x=NAN), "odometry: non-finite position"),
                          (self.odometry(vx=math.inf), "odometry: non-finite linear velocity"),
                          (self.odometry(qw=1.2), "odometry: orientation quaternion norm 1.2")):
            cmd, st = self.cycle(odom)
            self.expect_brake(cmd, st, why)
            self.assertEqual(st.state, "fault")
            self.flying()

        # An empty path, a NaN path: the next cycle brakes and names it; a good path recovers
        for poses, why in (([], "path: empty"), ([(1, 0, 1.5, 1), (NAN, 0, 1.5, 1)], "path: global path: waypoint 1 is not finite")):
            if poses:
                self.good_path(poses)
            else:
                self.path.publish(Path(header=Header(frame_id="world")))
                time.sleep(0.3)
            cmd, st = self.cycle()
            self.expect_brake(cmd, st, why)
            self.good_path()
            self.flying()

        # A cloud in an unknown frame, a cloud with a NaN point: the next cycle brakes
        for points, frame, why in (([(20, 0, 1)], "nowhere", "cloud: no transform from frame 'nowhere'"),
                                   ([(20, 0, 1), (NAN, 0, 1), (20, 1, 1)], "world", "cloud: point 1 of 3 is not finite")):
            self.cloud.publish(self.cloud_msg(points, frame))
            time.sleep(0.3)
            cmd, st = self.cycle()
            self.expect_brake(cmd, st, why)
            self.cloud.publish(self.cloud_msg([(20, 0, 1), (20, 1, 1)]))  # good data again (beyond O_u's range)
            time.sleep(0.3)
            self.flying()

        # A good cloud in the camera frame goes through tf2 into O_u: the point (2.5, -2, 0) in
        # test_cam is (3, 2.5, 1.5) in world; the markers show O_u's voxel there.
        self.cloud.publish(self.cloud_msg([(2.5, -2.0, 0.0)], frame="test_cam"))
        time.sleep(0.3)
        cmd, st = self.cycle()
        self.assertFalse(st.braking, st.reason)
        self.assertEqual(st.unknown_points, 1)
        key = cmd.header.stamp.to_nsec()
        deadline = time.time() + 5
        while key not in self.markers and time.time() < deadline:
            time.sleep(0.01)
        cubes = [p for m in self.markers[key].markers if m.ns == "unknown" for p in m.points]
        self.assertEqual(len(cubes), 1)
        for got, want in zip((cubes[0].x, cubes[0].y, cubes[0].z), (3.0, 2.5, 1.5)):
            self.assertLessEqual(abs(got - want), 0.1)  # the voxel's centre (voxel_size_m 0.1)

        # Odometry that stops: the clock goes on; a brake within odom_timeout_s + one cycle
        stamp0 = self.t
        cmd = st = None
        for _ in range(int(0.5 / PERIOD) + 2):
            self.step += 1
            self.t = round(self.step * PERIOD, 9)
            self.publish_clock(self.t)
            time.sleep(0.2)
            braked = [k for k, c in self.cmds.items() if k > rospy.Time.from_sec(stamp0).to_nsec() and is_zero(c.twist)]
            if braked:
                cmd = self.cmds[braked[0]]
                st = self.statuses[braked[0]][-1]
                break
        self.expect_brake(cmd, st, "odometry: none for")
        self.assertEqual(st.state, "no_odometry")
        self.assertLessEqual(cmd.header.stamp.to_sec() - stamp0, 0.5 + PERIOD + 1e-6, "brake at %.3f, last odometry at %.3f" % (cmd.header.stamp.to_sec(), stamp0))
        self.flying()

    def test_services_and_reconfigure(self):
        """~pause hovers, ~set_path checks like the topic, ~reset, dynamic_reconfigure of the
        weights (a bad set refused whole, a good one used from the next cycle)."""
        self.flying(1)
        pause = rospy.ServiceProxy("/omnidwa_planner/pause", SetBool)
        pause(True)
        cmd, st = self.cycle()
        self.expect_brake(cmd, st, "paused")
        self.assertEqual(st.state, "paused")
        pause(False)
        self.flying(1)

        set_path = rospy.ServiceProxy("/omnidwa_planner/set_path", SetPath)
        res = set_path(Path(header=Header(frame_id="world")))
        self.assertFalse(res.success)
        self.assertIn("path: empty", res.message)
        cmd, st = self.cycle()
        self.expect_brake(cmd, st, "path: empty")
        good = Path(header=Header(frame_id="world"))
        for i in range(41):
            ps = PoseStamped()
            ps.pose.position.x, ps.pose.position.z, ps.pose.orientation.w = 1.0 + 0.1 * i, 1.5, 1.0
            good.poses.append(ps)
        self.assertTrue(set_path(good).success)
        self.flying(1)

        rospy.ServiceProxy("/omnidwa_planner/reset", Empty)()
        self.flying(1)

        client = dynamic_reconfigure.client.Client("/omnidwa_planner", timeout=10)
        before = client.get_configuration(timeout=10)
        self.assertEqual(before["standard_goal"], 40.0)  # scenarios/default.yaml's weights
        self.assertEqual(before["standard_head"], 30.0)
        zero = {"standard_" + k: 0.0 for k in ("goal", "path", "head", "look", "clear", "face")}
        after = client.update_configuration(zero)  # every weight 0: refused
        self.assertEqual(after["standard_goal"], 40.0)
        after = client.update_configuration({"standard_goal": 80.0})
        self.assertEqual(after["standard_goal"], 80.0)
        _, st = self.cycle()
        i = list(st.cost_terms).index("goal")
        self.assertGreater(st.costs[i], 0.0)
        self.assertAlmostEqual(st.weighted_costs[i], 80.0 * st.costs[i], delta=1e-9 * max(1.0, st.weighted_costs[i]))


if __name__ == "__main__":
    rospy.init_node("fault_check")
    rostest.rosrun("omnidwa_ros", "fault_check", FaultCheck, sys.argv)
