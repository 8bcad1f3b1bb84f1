#!/usr/bin/env bash
# Re-makes docs/images/rviz.png: rviz (under Xvfb) showing the markers of one planning cycle of
# the default scenario flown through ROS (omnidwa_sim + omnidwa_planner, sim.launch).
#   scripts/ros-screenshot.sh [SIM_SECONDS]   (default 7: the vehicle is passing the first pillar)
# Needs a build with -DOMNIDWA_BUILD_ROS=ON in build/ and scripts/install-deps.sh --rviz.
# The flight runs at real time; at SIM_SECONDS the planner is paused (~pause: it hovers and
# publishes no more markers), so rviz keeps showing the markers of that one cycle.
# Starts its own Xvfb and ROS master on private numbers and stops them (by PID) at the end.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
sim_seconds="${1:-7}"
out=docs/images/rviz.png
[[ -x build/ros/run ]] || { echo "ros-screenshot: no build/ros/run: configure with -DOMNIDWA_BUILD_ROS=ON and build omnidwa_ros_nodes" >&2; exit 1; }
command -v Xvfb >/dev/null && command -v rviz >/dev/null || { echo "ros-screenshot: needs Xvfb and rviz: scripts/install-deps.sh --rviz" >&2; exit 1; }
# shellcheck disable=SC1091
source build/ros/setup.sh
display=":$(( 90 + RANDOM % 9 ))"
port=$(( 11400 + RANDOM % 500 ))
export ROS_MASTER_URI="http://localhost:${port}"
export DISPLAY="${display}"
export LIBGL_ALWAYS_SOFTWARE=1
pids=()
cleanup() {
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill "${pids[i]}" 2>/dev/null || true; wait "${pids[i]}" 2>/dev/null || true; done
}
trap cleanup EXIT
Xvfb "${display}" -screen 0 1200x800x24 -nolisten tcp >/dev/null 2>&1 &
pids+=($!)
sleep 1
roslaunch -p "${port}" omnidwa_ros sim.launch rviz:=true real_time_factor:=1.0 >/tmp/ros-screenshot-launch.log 2>&1 &
pids+=($!)
# Wait until simulated time passes SIM_SECONDS (the sim publishes /clock), then pause.
python3 - "${sim_seconds}" <<'EOF'
import sys, time
import rospy
from rosgraph_msgs.msg import Clock
from std_srvs.srv import SetBool
target = float(sys.argv[1])
rospy.init_node("ros_screenshot", anonymous=True, disable_signals=True)
now = [0.0]
rospy.Subscriber("/clock", Clock, lambda m: now.__setitem__(0, m.clock.to_sec()))
deadline = time.time() + 120
while time.time() < deadline and now[0] < target:
    time.sleep(0.05)
if now[0] < target:
    sys.exit("ros-screenshot: simulated time did not reach %.1f s (see /tmp/ros-screenshot-launch.log)" % target)
rospy.wait_for_service("/omnidwa_planner/pause", timeout=10)
rospy.ServiceProxy("/omnidwa_planner/pause", SetBool)(True)
print("ros-screenshot: paused the planner at t=%.2f s" % now[0])
EOF
sleep 4  # rviz draws the last cycle's markers
mkdir -p docs/images
python3 - "${display}" "${out}" <<'EOF'
import sys
from PIL import ImageGrab
ImageGrab.grab(xdisplay=sys.argv[1]).save(sys.argv[2])
EOF
echo "ros-screenshot: wrote ${out}"
