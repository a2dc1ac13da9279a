"""What the bringup launch files start, read through roslaunch's own loader (nothing is started):
which nodes each combination of arguments gives, their ports, remaps and machines, and that every
node's executable exists."""
import os

import pytest
import roslaunch.config
import roslaunch.core
import roslib.packages
import rospkg

from rosshaun_bringup.launcher import MAPPING, MOWING, parse_modes

LAUNCH_DIR = os.path.join(rospkg.RosPack().get_path("rosshaun_bringup"), "launch")

BASE = {"robot_state_publisher", "serial_node", "rosshaun_hw_iface_node", "state_mux", "three_sd_lidar",
        "cmd_vel_mux", "launcher", "wheel_joint_states"}
MAPPING_NODES = {"slam_gmapping", "field_mapper", "map_store"}
MOWING_NODES = {"map_server", "amcl", "move_base", "field_publisher", "path_planner", "cutter_control",
                "cutting_coverage"}


def load(name, *args, assign_machines=True):
    # assign_machines=False: a robot host name that does not resolve here is not looked up
    return roslaunch.config.load_config_default([(os.path.join(LAUNCH_DIR, name), list(args))], None,
                                                assign_machines=assign_machines)


def nodes(cfg):
    return {n.name: n for n in cfg.nodes}


def param(cfg, name):
    return cfg.params[name].value


def test_rosshaun_launch_starts_nothing_by_default():
    assert nodes(load("rosshaun.launch")) == {}


def test_every_node_behind_its_argument():
    for arg, expected in [("description", "robot_state_publisher"), ("rosserial", "serial_node"),
                          ("hw_iface", "rosshaun_hw_iface_node"), ("state_mux", "state_mux"),
                          ("scanner", "three_sd_lidar"), ("mux", "cmd_vel_mux"), ("launcher", "launcher"),
                          ("joystick", "joy_node"), ("imu", "razor_imu"), ("odom_fusion", "odom_fusion"),
                          ("rviz", "rviz"), ("record", "record")]:
        assert set(nodes(load("rosshaun.launch", f"{arg}:=true"))) >= {expected}, arg


def test_initial_launch_is_the_robot_base_on_the_usb_boards():
    cfg = load("initial.launch")
    assert set(nodes(cfg)) == BASE | {"joy_node", "ps3_2_cmd"}
    assert param(cfg, "/serial_node/port") == "/dev/rosshaun_mega"
    assert param(cfg, "/three_sd_lidar/port") == "/dev/rosshaun_nano"
    assert param(cfg, "/joy_node/dev") == "/dev/input/js0"
    assert param(cfg, "/launcher/initial_mode") == "idle"
    assert nodes(cfg)["cmd_vel_mux"].remap_args == [["cmd_vel", "mobil_base_controller/cmd_vel"]]
    assert "/use_sim_time" not in cfg.params


def test_launcher_modes_point_at_the_mode_launch_files():
    cfg = load("initial.launch", "map:=/tmp/lawn", "mode:=mowing", "initial_pose_x:=1.5")
    def args(mode):
        prefix = f"/launcher/modes/{mode}/args/"
        return {k[len(prefix):]: p.value for k, p in cfg.params.items() if k.startswith(prefix)}

    modes = {m: {"file": param(cfg, f"/launcher/modes/{m}/file"), "args": args(m)} for m in (MAPPING, MOWING)}
    resolved = parse_modes(modes, lambda spec: os.path.join(LAUNCH_DIR, spec.split("/", 1)[1]))
    assert os.path.basename(resolved[MAPPING].file) == "mapping.launch"
    assert os.path.basename(resolved[MOWING].file) == "mowing.launch"
    assert resolved[MAPPING].args == ("map:=/tmp/lawn",)
    assert set(resolved[MOWING].args) == {"map:=/tmp/lawn", "initial_pose_x:=1.5", "initial_pose_y:=0.0",
                                          "initial_pose_a:=0.0"}
    assert all(os.path.isfile(resolved[m].file) for m in (MAPPING, MOWING))
    assert param(cfg, "/launcher/initial_mode") == "mowing"


def test_sim_launch_points_the_drivers_at_the_simulator_ptys():
    cfg = load("sim.launch", "device_dir:=/tmp/devs", "world:=small_lawn", "real_time_factor:=5")
    assert set(nodes(cfg)) == BASE | {"simulator"}
    assert param(cfg, "/use_sim_time") is True
    assert param(cfg, "/simulator/world") == "small_lawn"
    assert param(cfg, "/simulator/real_time_factor") == 5.0
    assert param(cfg, "/simulator/devices") == ["nano_lidar", "mega"]
    assert param(cfg, "/simulator/device_dir") == "/tmp/devs"
    assert param(cfg, "/serial_node/port") == "/tmp/devs/mega"
    assert param(cfg, "/three_sd_lidar/port") == "/tmp/devs/nano_lidar"
    assert param(cfg, "/rosshaun_hw_iface_node/wheel_radius_multiplier") == pytest.approx(0.99)


def test_sim_with_imu_adds_the_emulated_razor_and_the_ekf_owns_odom_tf():
    cfg = load("sim.launch", "device_dir:=/tmp/devs", "imu:=true", "odom_fusion:=true")
    assert param(cfg, "/simulator/devices") == ["nano_lidar", "mega", "razor_imu"]
    assert param(cfg, "/razor_imu/port") == "/tmp/devs/razor_imu"
    assert param(cfg, "/rosshaun_hw_iface_node/enable_odom_tf") is False
    assert param(cfg, "/odom_fusion/publish_tf") is True


def test_mapping_mode_without_launcher():
    cfg = load("rosshaun.launch", "mode:=mapping", "map:=/tmp/lawn")
    assert set(nodes(cfg)) == MAPPING_NODES
    assert param(cfg, "/field/map") == "/tmp/lawn"
    assert param(cfg, "/slam_gmapping/particles") == 30


def test_mowing_mode_without_launcher():
    cfg = load("rosshaun.launch", "mode:=mowing", "map:=/tmp/lawn")
    n = nodes(cfg)
    assert set(n) == MOWING_NODES
    assert n["map_server"].args == "/tmp/lawn.yaml"
    assert ["cmd_vel", "nav_vel"] in n["move_base"].remap_args
    assert ["odom", "mobil_base_controller/odom"] in n["move_base"].remap_args
    assert param(cfg, "/field/map") == "/tmp/lawn"
    assert param(cfg, "/amcl/use_map_topic") is True


def test_with_the_launcher_the_mode_nodes_are_left_to_it():
    cfg = load("initial.launch", "mode:=mapping")
    assert not (set(nodes(cfg)) & (MAPPING_NODES | MOWING_NODES))


def test_unknown_mode_is_refused():
    with pytest.raises(roslaunch.core.RLException, match="bogus"):
        load("rosshaun.launch", "mode:=bogus")


def test_robot_nodes_go_to_the_robot_machine_and_rviz_stays_here():
    cfg = load("initial.launch", "robot_address:=rosshaun-pi", "rviz:=true", assign_machines=False)
    n = nodes(cfg)
    assert cfg.machines["robot"].address == "rosshaun-pi"
    assert {name for name, node in n.items() if node.machine_name == "robot"} == BASE | {"joy_node", "ps3_2_cmd"}
    assert n["rviz"].machine_name is None


def test_pc_launch_starts_rviz_with_the_shipped_config():
    cfg = load("pc.launch")
    rviz = nodes(cfg)["rviz"]
    config = rviz.args.split("-d ", 1)[1]
    assert os.path.isfile(config) and config.endswith("rviz/rosshaun.rviz")


@pytest.mark.parametrize("name,args", [("initial.launch", ["rviz:=true", "record:=true", "imu:=true", "odom_fusion:=true",
                                                           "keyboard:=true", "pad_keyboard:=true"]),
                                       ("sim.launch", []), ("mapping.launch", []), ("mowing.launch", [])])
def test_every_node_executable_exists(name, args):
    for node in load(name, *args).nodes:
        assert roslib.packages.find_node(node.package, node.type), f"{name}: {node.package}/{node.type} not found"
