#!/usr/bin/env bash
# Installs the Debian bookworm packages seqsync needs to build, test and fuzz:
# apt-get update, then apt-get install -y --no-install-recommends of the list below.
# Then installs the JavaScript library the 3D replays inline (three.js, pinned in web/package.json
# and web/package-lock.json) with `npm ci` into web/node_modules (ignored by git), unless it is
# there already; the build embeds it into the seqsync binary (src/eval/CMakeLists.txt).
# Runs apt through sudo when not root. When every package is already installed it does nothing
# (set SEQSYNC_FORCE_APT=1 to run apt anyway); SEQSYNC_SKIP_DEPS=1 skips the step entirely.
set -euo pipefail

packages=(
  # C++ toolchain (g++ 12 for the main build, clang 14 + libc++ 14 + libFuzzer for the fuzzers)
  build-essential cmake g++
  clang-14 libc++-14-dev libc++abi-14-dev libclang-rt-14-dev
  # the formatting check of make test (clang-format 14, the .clang-format of the tree)
  clang-format-14
  # libraries
  libeigen3-dev libsvm-dev liblinear-dev nlohmann-json3-dev libcli11-dev libmujoco-dev
  # seqsync import hdf5 (ALOHA, robomimic episodes): the HDF5 C library, serial flavour
  libhdf5-dev
  # bookworm's libmujoco-dev CMake target names /usr/include/libqhull_r/ without depending on it
  libqhull-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  # Python bindings and their tests
  pybind11-dev python3-dev python3-numpy python3-pytest python3-sklearn
  # the HDF5 import's tests write their episodes with h5py
  python3-h5py
  # the Python examples' plots
  python3-matplotlib
  # the demo report: off-screen pictures (OSMesa, libpng), graphs (graphviz), its browser test (chromium)
  libosmesa6-dev libpng-dev chromium graphviz pkg-config fonts-liberation
  # evaluation across processes (mpirun seqsync eval|sweep, SEQSYNC_BUILD_MPI) and its test
  openmpi-bin libopenmpi-dev
  # seqsync view's three.js (npm ci, below)
  npm
  # import rosbag and ros teach: bag files through the pure-Python rosbag (bookworm's C++ rosbag
  # headers do not compile: docs/ros_bags.md) and the message packages it reads and writes
  python3-rosbag python3-std-msgs python3-geometry-msgs python3-sensor-msgs python3-tf2-msgs python3-rosgraph-msgs
  # ROS 1 nodes (SEQSYNC_BUILD_ROS: seqsync ros executor|sim): roscpp and the message headers they use,
  # rosmaster/roslaunch (ros-core) for the tests' private master and the launch example, rospy and the
  # diagnostic messages for the tests' feeder node (tests/ros/ros_test_node.py; the other Python
  # messages are above)
  ros-core libroscpp-dev libstd-msgs-dev libgeometry-msgs-dev libsensor-msgs-dev libtf2-msgs-dev
  libdiagnostic-msgs-dev libros-rosgraph-msgs-dev
  python3-rospy python3-diagnostic-msgs
)

if [[ "${SEQSYNC_SKIP_DEPS:-0}" == 1 ]]; then
  echo "install_deps: skipped (SEQSYNC_SKIP_DEPS=1)" >&2
  exit 0
fi

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# three.js into web/node_modules, exactly the locked version (npm ci).
install_three() {
  if [[ -f "$repo/web/node_modules/three/build/three.module.min.js" ]]; then return 0; fi
  echo "install_deps: npm ci --prefix $repo/web (three.js)" >&2
  npm ci --ignore-scripts --no-audit --no-fund --prefix "$repo/web"
}

missing=()
wanted=()
for p in "${packages[@]}"; do
  # NodeSource's nodejs package provides (and conflicts with) Debian's npm: its npm counts.
  if [[ "$p" == npm ]] && command -v npm >/dev/null 2>&1; then continue; fi
  wanted+=("$p")
  if [[ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)" != "install ok installed" ]]; then
    missing+=("$p")
  fi
done
if [[ ${#missing[@]} -eq 0 && "${SEQSYNC_FORCE_APT:-0}" != 1 ]]; then
  echo "install_deps: all ${#packages[@]} packages are installed" >&2
  install_three
  exit 0
fi

sudo=()
if [[ "$(id -u)" -ne 0 ]]; then
  if ! command -v sudo >/dev/null 2>&1; then
    echo "install_deps: not root and sudo is not available; install as root: ${missing[*]}" >&2
    exit 1
  fi
  sudo=(sudo)
fi

echo "install_deps: installing ${missing[*]:-(forced)}" >&2
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update
"${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${wanted[@]}"
install_three
