"""amcl replacement: Augmented MCL with KLD-sampling, vectorised with numpy (no ROS import).

Modules: ``params`` (amcl's parameters), ``motion`` (odometry models), ``sensor`` (laser
models), ``kld`` (KLD-sampling bound and bins), ``cluster`` (pose estimate), ``filter`` (the
filter). The node is ``nodes/amcl``.
"""
from .filter import AbsoluteFix, AugmentedMcl, LostDetector, PoseJump, UpdateReport
from .params import AmclParams, ParameterError
from .sensor import Beams, LaserModel, select_beams

__all__ = ["AbsoluteFix", "AugmentedMcl", "LostDetector", "PoseJump", "UpdateReport", "AmclParams", "ParameterError",
           "Beams", "LaserModel", "select_beams"]
