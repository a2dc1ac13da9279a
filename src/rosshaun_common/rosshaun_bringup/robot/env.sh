#!/usr/bin/env bash
# roslaunch's env-loader for a remote machine (robot_address / pc_address): sources the workspace
# and runs the command roslaunch gives. setup_robot.sh installs it as /opt/rosshaun/env.sh with
# @ROOT@ (the workspace) filled in.
export PATH="/usr/bin:$PATH"
source "@ROOT@/devel/setup.bash"
exec "$@"
