#!/usr/bin/env bash
# vantage_ros installed as ROS users install packages: the repository copied into a fresh catkin
# workspace's src/ (its tracked and untracked-not-ignored files, as a clone has them), built with
# Debian's catkin_make, then `catkin_make install`; from the devel/ and then the install/ space,
# `roslaunch vantage_ros vantage.launch robot:=NAME` must start the workspace's node on BUNDLE
# (its status on the topic, the robot profile in effect) on a master of its own.
# usage: catkin_ws.sh SOURCE_DIR WORK_DIR BUNDLE [JOBS]
set -euo pipefail
src=$1 work=$2 bundle=$3 jobs=${4:-2}
ws=$work/catkin_ws
rm -rf "$ws"
mkdir -p "$ws/src/vantage"
if git -C "$src" rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  (cd "$src" && git ls-files -co --exclude-standard -z |
    tar --null --ignore-failed-read -T - -cf -) | tar -xf - -C "$ws/src/vantage"
else
  tar -C "$src" --exclude=./build --exclude=./.venv -cf - . | tar -xf - -C "$ws/src/vantage"
fi
cd "$ws"
# Debian's catkin and ROS Python modules are the system Python's, whatever python3 is on PATH.
export PATH=/usr/bin:$PATH
start=$(date +%s)
catkin_make -j"$jobs" -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
  > "$work/catkin_make.log" 2>&1 ||
  { tail -40 "$work/catkin_make.log"; echo "catkin_make failed (log: $work/catkin_make.log)"; exit 1; }
catkin_make install -j"$jobs" > "$work/catkin_install.log" 2>&1 ||
  { tail -40 "$work/catkin_install.log"; echo "catkin_make install failed"; exit 1; }
echo "catkin_make and install: $(( $(date +%s) - start )) s"

port=$(( 20000 + RANDOM % 20000 ))
for space in devel install; do
  (
    set +u  # catkin's setup scripts read unset variables
    # shellcheck disable=SC1090
    source "$ws/$space/setup.bash"
    set -u
    export ROS_MASTER_URI=http://localhost:$port ROS_HOSTNAME=localhost
    where=$(rospack find vantage_ros)
    case $space in
      devel) [[ $where == "$ws/src/vantage/ros" ]] ;;
      install) [[ $where == "$ws/install/share/vantage_ros" ]] ;;
    esac || { echo "$space: rospack finds vantage_ros at $where"; exit 1; }
    export ROS_HOME=$work/ros_home
    roslaunch -p "$port" vantage_ros vantage.launch bundle:="$bundle" robot:=turtlebot2_kinect \
      mode:=publish_only reset:=true > "$work/roslaunch-$space.log" 2>&1 &
    launch=$!
    trap 'kill -INT $launch 2> /dev/null; wait $launch 2> /dev/null || true' EXIT
    status=""
    for _ in $(seq 60); do  # the master roslaunch starts comes up first
      status=$(timeout 10 rostopic echo -n 1 /vantage/status 2> /dev/null) && break
      sleep 1
    done
    [[ -n $status ]] ||
      { cat "$work/roslaunch-$space.log"; echo "$space: no status from vantage_node"; exit 1; }
    grep -q "policy: \"viewpoint_time\"" <<< "$status"
    # The node read the profile: it says so at start (INFO, buffered when not a terminal) or,
    # for this bundle baked without one, warns that it sets only the speeds.
    grep -q "robot turtlebot2_kinect\|~robot turtlebot2_kinect sets only" \
      "$work/roslaunch-$space.log" ||
      { cat "$work/roslaunch-$space.log"; echo "$space: the robot profile is not in effect"; exit 1; }
    echo "$space: roslaunch vantage_ros vantage.launch robot:=turtlebot2_kinect runs $where's node"
  )
done
