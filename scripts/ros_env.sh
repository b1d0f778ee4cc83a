# Source this (bash) to use the project's ROS 2 graph: the venv, the built workspace and an
# isolated DDS domain on localhost. `lexpol` commands and the tests set the same themselves.
_lexpol_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export VIRTUAL_ENV=$_lexpol_root/.venv
export PATH=$VIRTUAL_ENV/bin:$PATH
export AMENT_PREFIX_PATH=$VIRTUAL_ENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}
# shellcheck disable=SC1091
source "$_lexpol_root/ros_ws/install/local_setup.bash"
export ROS_AUTOMATIC_DISCOVERY_RANGE=${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}
export MUJOCO_GL=${MUJOCO_GL:-egl}
# the caches setup.sh warms (embeddings, task classifiers); the library's default is ~/.cache/lexpol
export LEXPOL_CACHE=${LEXPOL_CACHE:-$_lexpol_root/.cache/lexpol}
unset _lexpol_root
