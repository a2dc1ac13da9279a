"""The launch file parses and starts the driver node with its parameters."""
import os

import roslaunch.config
import roslaunch.xmlloader

LAUNCH = os.path.join(os.path.dirname(__file__), "..", "..", "launch", "three_sd_lidar.launch")


def test_launch_file_loads():
    config = roslaunch.config.ROSLaunchConfig()
    roslaunch.xmlloader.XmlLoader().load(LAUNCH, config, argv=["port:=/tmp/pty0"], verbose=False)
    node, = config.nodes
    assert (node.package, node.type, node.name) == ("three_sd_lidar", "three_sd_lidar_node", "three_sd_lidar")
    assert config.params["/three_sd_lidar/port"].value == "/tmp/pty0"
    assert config.params["/three_sd_lidar/motion_compensation"].value is True
