#!/usr/bin/env bash
# Installs every Debian 12 package omnidwa needs, and only those that are missing.
# Idempotent and non-interactive; runs `apt-get update` at most once, and only when
# something is missing. Needs root (or sudo). Usage: scripts/install-deps.sh [--ros] [--rviz] [--fuzz] [--no-browser]
set -euo pipefail

# The one list of the project's Debian packages (see docs/architecture.md).
packages=(
  # toolchain
  g++ make cmake ninja-build pkg-config ca-certificates
  # core
  libeigen3-dev libnanoflann-dev
  # io
  libassimp-dev libyaml-cpp-dev nlohmann-json3-dev libsdformat-dev
  # sim
  libembree-dev libfcl-dev libccd-dev libtbb-dev
  # global planning (omnidwa::global)
  libompl-dev
  # apps
  libcli11-dev libfmt-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # plots (run with Debian's /usr/bin/python3)
  python3 python3-matplotlib python3-numpy
  # replay page (`omnidwa view` inlines three.js r111) and its browser test (ctest viewer.browser:
  # headless Chromium; ~122 MB download, ~414 MB installed, ~20 s to install here; --no-browser
  # leaves it out and the test is then skipped with a message)
  libjs-three chromium
)
# --ros: the ROS 1 nodes and rostests (-DOMNIDWA_BUILD_ROS=ON, docs/ros.md): roscpp, tf2, the
# message headers and definitions, gencpp/genpy, dynamic_reconfigure, rostest/roslaunch/rosbag
# and the Python messages the test nodes import (~1.7 min to install here).
ros_packages=(
  libroscpp-dev librostest-dev libtf2-ros-dev libstd-msgs-dev libnav-msgs-dev libsensor-msgs-dev
  libgeometry-msgs-dev libvisualization-msgs-dev libstd-srvs-dev
  ros-std-msgs ros-geometry-msgs ros-nav-msgs ros-sensor-msgs ros-visualization-msgs
  libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure
  python3-genmsg python3-gencpp python3-genpy
  rosout python3-rosmaster python3-rostest python3-roslaunch python3-rosbag python3-rostopic
  python3-rosnode python3-rospy python3-std-msgs python3-geometry-msgs python3-nav-msgs
  python3-sensor-msgs python3-visualization-msgs python3-std-srvs python3-tf2-msgs
)
# --rviz: rviz under a virtual X server, for scripts/ros-screenshot.sh (~0.5 min more)
rviz_packages=(rviz xvfb xauth)
# --fuzz: clang and its runtime (libFuzzer, ASan, UBSan) for scripts/fuzz.sh; the runtime is
# only a Recommends of clang, so it is named here.
fuzz_packages=(clang libclang-rt-14-dev)
for arg in "$@"; do
  case "$arg" in
    --ros) packages+=("${ros_packages[@]}") ;;
    --rviz) packages+=("${ros_packages[@]}" "${rviz_packages[@]}") ;;
    --fuzz) packages+=("${fuzz_packages[@]}") ;;
    --no-browser) packages=("${packages[@]/chromium}") ;;
    *) echo "install-deps: unknown option $arg (use --ros, --rviz, --fuzz, --no-browser)" >&2; exit 2 ;;
  esac
done
packages=(${packages[@]})  # drop the emptied entry

sudo_cmd=()
if [[ "$(id -u)" != 0 ]]; then
  if command -v sudo >/dev/null 2>&1; then sudo_cmd=(sudo); else
    echo "install-deps: run as root or install sudo" >&2; exit 1; fi
fi

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} missing package(s): ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
