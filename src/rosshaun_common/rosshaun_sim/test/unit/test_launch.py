"""sim.launch parses (a typo fails CI, not a demo) and sets only parameters the node knows."""
import dataclasses
import os

import roslaunch.config
import roslaunch.xmlloader

from rosshaun_sim.params import SimulatorParams

LAUNCH = os.path.join(os.path.dirname(__file__), "..", "..", "launch", "sim.launch")


def test_sim_launch_loads_and_its_parameters_are_the_nodes():
    config = roslaunch.config.ROSLaunchConfig()
    roslaunch.xmlloader.XmlLoader().load(os.path.normpath(LAUNCH), config, verbose=False)
    assert [n.type for n in config.nodes] == ["simulator"]
    assert config.params["/use_sim_time"].value is True
    known = {f.name for f in dataclasses.fields(SimulatorParams)}
    given = {name[len("/simulator/"):].split("/")[0] for name in config.params if name.startswith("/simulator/")}
    assert given and given <= known
    params = SimulatorParams.from_params(lambda name, default: config.params[f"/simulator/{name}"].value
                                         if f"/simulator/{name}" in config.params else default)
    assert params.world == "garden_default"
