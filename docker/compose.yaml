# Two machines as on the real robot: `robot` (roscore + the stack, the Pi's role) and `pc`
# (rviz, the operator's laptop), sharing one ROS master. rviz needs the host's X server:
#   xhost +local:docker && docker compose -f docker/compose.yaml up
services:
  robot:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: rosshaun:latest
    hostname: robot
    environment:
      ROS_MASTER_URI: http://robot:11311
      ROS_HOSTNAME: robot
    command: ["bash", "-c", "source devel/setup.bash && roslaunch rosshaun_bringup rosshaun.launch"]

  pc:
    image: rosshaun:latest
    hostname: pc
    depends_on: [robot]
    environment:
      ROS_MASTER_URI: http://robot:11311
      ROS_HOSTNAME: pc
      DISPLAY: ${DISPLAY:-:0}
      QT_X11_NO_MITSHM: "1"
    volumes:
      - /tmp/.X11-unix:/tmp/.X11-unix:rw
    command: ["bash", "-c", "source devel/setup.bash && rviz"]
