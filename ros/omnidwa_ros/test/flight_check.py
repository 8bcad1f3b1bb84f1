#!/usr/bin/env python3
"""rostest node: a scenario flown through ROS (omnidwa_planner + omnidwa_sim in lockstep on
/clock) reaches the goal with 0 ground-truth collisions, with the outcome `omnidwa run` gives
on the same file; optionally (e7) an evasion through the threat topic; optionally a bag of the
flight recorded with `rosbag record` and its topics checked."""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rosbag
import rosgraph
import roslib.packages
import rospy
import rostest
from geometry_msgs.msg import TwistStamped
from std_srvs.srv import Empty
from omnidwa_ros.msg import PlannerStatus, SimStatus

WALL_LIMIT_S = 240.0


def same(a, b, tol):
    """Equal, numbers within tol * max(1, |b|) (tol 0: bit for bit)."""
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k], tol) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(same(x, y, tol) for x, y in zip(a, b))
    if isinstance(a, float) or isinstance(b, float):
        return isinstance(a, (int, float)) and isinstance(b, (int, float)) and abs(a - b) <= tol * max(1.0, abs(b))
    return a == b


class FlightCheck(unittest.TestCase):
    def setUp(self):
        self.statuses = []
        self.sim = []
        self.commands = 0
        rospy.Subscriber("status", PlannerStatus, self.statuses.append, queue_size=1000)
        rospy.Subscriber("sim_status", SimStatus, self.sim.append, queue_size=1000)
        rospy.Subscriber("cmd_twist", TwistStamped, self.on_cmd, queue_size=1000)

    def on_cmd(self, _):
        self.commands += 1

    def wait_for_subscriber(self, node, topics):
        master = rosgraph.Master(rospy.get_name())
        deadline = time.time() + 30
        while time.time() < deadline:
            subs = {t: n for t, n in master.getSystemState()[1]}
            if all(node in subs.get(t, []) for t in topics):
                return
            time.sleep(0.1)
        self.fail("the bag recorder did not subscribe to %s" % topics)

    def omnidwa_run(self, scenario):
        out = tempfile.mkdtemp(prefix="omnidwa_run_")
        exe = os.environ.get("OMNIDWA_BIN", "omnidwa")
        subprocess.run([exe, "run", scenario, "--out", out], check=True, stdout=subprocess.DEVNULL)
        self.run_log = os.path.join(out, "log.jsonl")
        with open(os.path.join(out, "summary.json")) as f:
            return json.load(f)

    def compare_logs(self, ros_log, run_log):
        """The planner node's log (~log_file) and `omnidwa run`'s log.jsonl: the same cycles,
        bit for bit in what the planner saw and decided (timing fields and the fields only the
        simulator knows aside; t to the ROS stamp's resolution)."""
        def cycles(path):
            with open(path) as f:
                return [r for r in map(json.loads, f) if "pose" in r]
        a, b = cycles(ros_log), cycles(run_log)
        self.assertEqual(len(a), len(b), "cycle count: ROS %d, omnidwa run %d" % (len(a), len(b)))
        for ra, rb in zip(a, b):
            # t through a ROS stamp (sec, nsec): the same to the stamp's 1 ns, not to the bit
            self.assertAlmostEqual(ra["t"], rb["t"], delta=1e-9)
            tol = float(rospy.get_param("~log_tolerance", 0.0))
            for k in ("pose", "twist", "command", "state", "mode", "status", "costs", "weighted", "total_cost",
                      "counts", "progress_m", "local_goal", "threats", "unknown_points"):
                self.assertTrue(same(ra.get(k), rb.get(k), tol), "cycle t=%s: %s differs: ROS %s, omnidwa run %s" % (
                    rb.get("t"), k, ra.get(k), rb.get(k)))

    def test_flight(self):
        scenario = rospy.get_param("~scenario")
        expect_evasion = rospy.get_param("~expect_evasion", False)
        bag_file = rospy.get_param("~bag", "")
        recorder = None
        if bag_file:
            record = roslib.packages.find_node("rosbag", "record")[0]
            topics = ["/odometry", "/cmd_twist", "/status", "/path", "/sim_status", "/omnidwa_planner/markers", "/tf"]
            os.makedirs(os.path.dirname(bag_file), exist_ok=True)
            recorder = subprocess.Popen([record, "-O", bag_file, "__name:=flight_bag"] + topics, stdout=subprocess.DEVNULL)
            self.wait_for_subscriber("/flight_bag", topics)
        # The sim waits for ~start (~wait_for_start) until this node and the recorder listen.
        self.wait_for_subscriber(rospy.get_name(), ["/status", "/sim_status", "/cmd_twist"])
        time.sleep(1.0)  # the subscribers' connections to the publishers
        rospy.wait_for_service("/omnidwa_sim/start", timeout=60)
        rospy.ServiceProxy("/omnidwa_sim/start", Empty)()
        try:
            end = None
            wall0 = time.time()
            while time.time() - wall0 < WALL_LIMIT_S and not rospy.is_shutdown():
                done = [s for s in self.statuses if s.state in ("goal_reached", "stalled")]
                if done or any(s.collisions > 0 for s in self.sim):
                    end = done[0] if done else None
                    break
                time.sleep(0.05)
            time.sleep(0.5)  # the sim's status for the last cycle
            self.assertIsNotNone(end, "no goal_reached/stalled status in %.0f s (last: %s)" % (
                WALL_LIMIT_S, self.statuses[-1].state if self.statuses else "none"))
            self.assertEqual(end.state, "goal_reached", "the flight ended %s: %s" % (end.state, end.message))
            self.assertTrue(self.sim, "no sim_status received")
            self.assertEqual(max(s.collisions for s in self.sim), 0, "ground-truth collision: " + self.sim[-1].last_event)
            self.assertEqual(max(s.lockstep_timeouts for s in self.sim), 0, "lockstep lost a cycle")
            faults = [s for s in self.statuses if s.braking and s.state == "fault"]
            self.assertFalse(faults, "boundary faults in a clean flight: %s" % (faults[0].reason if faults else ""))
            flight_time = end.header.stamp.to_sec()
            if expect_evasion:
                evades = [s for s in self.statuses if s.state == "evade"]
                self.assertTrue(evades, "no evade cycle: the threat on the threat topic was not evaded")
                self.assertTrue(any(s.threats > 0 for s in self.statuses), "no threat reached the supervisor")
                self.assertTrue(any("-> evade" in t for s in self.statuses for t in s.transitions))
            # The same outcome as `omnidwa run` on the same file (same seed).
            ref = self.omnidwa_run(scenario)
            self.assertEqual(ref["outcome"], "success")
            self.assertEqual(ref["collisions"], 0)
            rospy.loginfo("flight through ROS: goal at t=%.3f s; omnidwa run: %.3f s, %d cycles; min clearance %.3f m (run %.3f m)",
                          flight_time, ref["flight_time_s"], ref["planning_cycles"], self.sim[-1].min_clearance,
                          ref["min_clearance_m"])
            # Lockstep on simulated time: the same cycles, so the same goal time (to the stamp's ns).
            self.assertAlmostEqual(flight_time, ref["flight_time_s"], delta=1e-6)
            self.assertAlmostEqual(self.sim[-1].min_clearance, ref["min_clearance_m"], delta=1e-6)
            log_file = rospy.get_param("~log_file", "")
            if log_file:
                self.compare_logs(log_file, self.run_log)
        finally:
            if recorder:
                recorder.send_signal(signal.SIGINT)
                recorder.wait(timeout=20)
        if bag_file:
            self.check_bag(bag_file, ref["planning_cycles"])

    def check_bag(self, bag_file, cycles):
        with rosbag.Bag(bag_file) as bag:
            info = bag.get_type_and_topic_info().topics
            expected = {"/odometry": "nav_msgs/Odometry", "/cmd_twist": "geometry_msgs/TwistStamped",
                        "/status": "omnidwa_ros/PlannerStatus", "/path": "nav_msgs/Path",
                        "/sim_status": "omnidwa_ros/SimStatus",
                        "/omnidwa_planner/markers": "visualization_msgs/MarkerArray", "/tf": "tf2_msgs/TFMessage"}
            for topic, kind in expected.items():
                self.assertIn(topic, info, "topic %s not in the bag" % topic)
                self.assertEqual(info[topic].msg_type, kind)
                self.assertGreater(info[topic].message_count, 0)
            # Every cycle's odometry, command, status and markers are in the bag (the flight
            # started once the recorder listened): as many as `omnidwa run`'s planning cycles.
            for topic in ("/odometry", "/cmd_twist", "/status", "/omnidwa_planner/markers"):
                self.assertEqual(info[topic].message_count, cycles, topic)
            last = None
            for _, msg, _ in bag.read_messages(topics=["/status"]):
                last = msg
            self.assertEqual(last.state, "goal_reached")
            markers = next(m for _, m, _ in bag.read_messages(topics=["/omnidwa_planner/markers"]))
            namespaces = {m.ns for m in markers.markers}
            for ns in ("chosen", "rollouts", "spheres", "local_goal", "lookahead"):
                self.assertIn(ns, namespaces)
            self.assertEqual(sum(1 for m in markers.markers if m.ns == "spheres"), 10)


if __name__ == "__main__":
    rospy.init_node("flight_check")
    rostest.rosrun("omnidwa_ros", "flight_check", FlightCheck, sys.argv)
