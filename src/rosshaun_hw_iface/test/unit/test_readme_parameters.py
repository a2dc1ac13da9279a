"""The README's parameter tables list every parameter the cores define (one place, kept in sync)."""
import os

import pytest

from rosshaun_hw_iface import base_controller, ekf, razor

README = os.path.join(os.path.dirname(__file__), "..", "..", "README.md")


@pytest.mark.parametrize("module", [base_controller, razor, ekf], ids=lambda m: m.__name__)
def test_every_parameter_is_in_the_readme(module):
    with open(README) as f:
        text = f.read()
    missing = [name for name, _, _ in module.PARAMETERS if f"`~{name}`" not in text]
    assert not missing
