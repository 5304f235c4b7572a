# Source this: the environment the ROS tools need to find ara's nodes and messages (no catkin
# workspace; ros/CMakeLists.txt puts the packages ara_ros and ara_msgs in BUILD/ros).
#   source scripts/ros-env.sh [BUILD_DIR]     (default: build)
_ara_build=$(cd "${1:-build}" && pwd)
export ROS_PACKAGE_PATH=$_ara_build/ros${ROS_PACKAGE_PATH:+:$ROS_PACKAGE_PATH}
# Debian's ROS Python is /usr/bin/python3's; a pyenv or venv python3 earlier on PATH lacks it.
export PATH=/usr/bin:$PATH
export ROSCONSOLE_STDOUT_LINE_BUFFERED=1
unset _ara_build
