"""The product's mowing-mode amcl parameters (rosshaun_bringup/config/amcl.yaml) are amcl
parameters the node accepts, read the way the node reads them."""
from pathlib import Path

import yaml

from rosshaun_navigation.amcl.params import PARAMETERS, AmclParams

CONFIG = Path(__file__).resolve().parents[3] / "rosshaun_bringup" / "config" / "amcl.yaml"


def test_mowing_config_names_only_amcl_parameters_and_passes_validation():
    config = yaml.safe_load(CONFIG.read_text())
    assert set(config) <= set(PARAMETERS), f"unknown names in {CONFIG}: {set(config) - set(PARAMETERS)}"
    params = AmclParams.from_params(lambda name, default: config.get(name, default))
    for name, value in config.items():
        assert getattr(params, name) == value, name
