"""slam_gmapping's parameters: one place for each name, default, unit, range and meaning.

Names and defaults are gmapping's (http://wiki.ros.org/gmapping), so its documentation and
existing launch files apply. ``SlamParams.table()`` gives the rows of the README table.
"""
import math
from dataclasses import dataclass, fields


class ParamError(ValueError):
    """A parameter is out of range; the message names it."""


def _p(default, unit, low, high, doc):
    return {"default": default, "unit": unit, "low": low, "high": high, "doc": doc}


# name -> (default, unit, low, high, meaning); low/high None = unbounded, inclusive bounds.
SPEC = {
    "particles": _p(30, "", 1, 10000, "number of particles"),
    "delta": _p(0.05, "m", 1e-3, 10.0, "map resolution (cell side)"),
    "maxUrange": _p(80.0, "m", 0.01, None, "usable range: beams are cropped to it, max-range beams mark free space up to it"),
    "maxRange": _p(0.0, "m", 0.0, None, "sensor range: readings at or beyond it are no-returns; 0 = the scan's range_max"),
    "sigma": _p(0.05, "m^2", 1e-6, None, "scan matcher score kernel: exp(-d^2/sigma) per beam endpoint"),
    "kernelSize": _p(1, "cells", 0, 20, "search radius around each endpoint for an occupied cell"),
    "lstep": _p(0.05, "m", 1e-4, None, "initial translational step of the scan matcher"),
    "astep": _p(0.05, "rad", 1e-4, None, "initial angular step of the scan matcher"),
    "iterations": _p(5, "", 0, 100, "step refinements (halvings) of the scan matcher"),
    "lsigma": _p(0.075, "m^2", 1e-6, None, "beam likelihood: -d^2/lsigma per endpoint"),
    "ogain": _p(3.0, "", 1e-6, None, "gain smoothing the likelihood when weighting particles"),
    "proposalGain": _p(0.0, "", 0.0, None, "gain smoothing the scan's information in the improved proposal (the match's Gauss-Newton Gaussian is widened by it before its product with the odometry prediction); 0 = ogain"),
    "lskip": _p(0, "", 0, 1000, "use every (lskip+1)-th beam for likelihood and matching"),
    "minimumScore": _p(0.0, "", 0.0, None, "accept a scan match only above this score, else keep odometry"),
    "srr": _p(0.1, "m/m", 0.0, None, "odometry error in translation as a function of translation"),
    "srt": _p(0.2, "m/rad", 0.0, None, "odometry error in translation as a function of rotation"),
    "str": _p(0.1, "rad/m", 0.0, None, "odometry error in rotation as a function of translation"),
    "stt": _p(0.2, "rad/rad", 0.0, None, "odometry error in rotation as a function of rotation"),
    "linearUpdate": _p(1.0, "m", 0.0, None, "process a scan after this much travel"),
    "angularUpdate": _p(0.5, "rad", 0.0, None, "process a scan after this much rotation"),
    "temporalUpdate": _p(-1.0, "s", None, None, "process a scan after this long without one; <0 disables"),
    "resampleThreshold": _p(0.5, "", 0.0, 1.0, "resample when N_eff < resampleThreshold * particles"),
    "llsamplerange": _p(0.01, "m", 0.0, None, "gmapping: translational half-width of the proposal's sample neighbourhood; accepted for compatibility, unused here (the proposal is the product of the match's Gauss-Newton Gaussian and the odometry prediction)"),
    "llsamplestep": _p(0.01, "m", 1e-5, None, "gmapping: translational step of that neighbourhood; unused, as llsamplerange"),
    "lasamplerange": _p(0.005, "rad", 0.0, None, "gmapping: angular half-width of that neighbourhood; unused, as llsamplerange"),
    "lasamplestep": _p(0.005, "rad", 1e-5, None, "gmapping: angular step of that neighbourhood; unused, as llsamplerange"),
    "xmin": _p(-100.0, "m", None, None, "gmapping's initial map extent; accepted for compatibility (see README: the map grows in tiles)"),
    "ymin": _p(-100.0, "m", None, None, "as xmin"),
    "xmax": _p(100.0, "m", None, None, "as xmin"),
    "ymax": _p(100.0, "m", None, None, "as xmin"),
    "occ_thresh": _p(0.25, "", 0.0, 1.0, "published cell is occupied when hits/visits exceeds this"),
    "matchThreshold": _p(0.0, "", 0.0, 1.0, "scan matcher: a cell is an obstacle to match against when hits/visits exceeds this (and it was hit matchMinimumHits times). Below occ_thresh on purpose: beams that end a little long or graze a wall count visits in its band of cells, unevenly along it, and matching against the thinned band bends the map (a straight fence seen by the 3sd scanner drifted 0.35 deg per scan at 0.25)"),
    "matchMinimumHits": _p(2, "", 1, None, "scan matcher: a cell is an obstacle to match against only after this many hits, so a single stray echo or one scan mapped at a wrong pose does not attract later scans"),
    "freeMargin": _p(0.0, "m", 0.0, None, "map update: a beam that hits an obstacle marks free space only up to this far before its endpoint (never closer than half a cell, gmapping's rule and the default 0): about the range noise, so beams ending a little long do not clear the cells where other beams' endpoints on the same surface fall (a thin tree trunk seen from all round, whose hits/visits otherwise stays under occ_thresh)"),
    "occMinimumHits": _p(1, "", 1, None, "published map: a cell is occupied only after this many hits (and hits/visits above occ_thresh); 1 is gmapping's rule, 2 keeps single stray echoes and single misplaced endpoints out of the map"),
    "turnMaxTranslation": _p(0.0, "m", 0.0, None, "while turning on the spot (a processed step that moves less than this and turns at least angularUpdate / 2), each particle matches against its map as it was before the turn began, not against the turn's own earlier scans (registered at the turn's odometry-led poses); 0 disables (gmapping's rule: always the whole map)"),
    "refineIterations": _p(0, "", 0, 20, "published map: rounds of refining the best particle's trajectory before drawing the map from it; each round matches every processed scan against the map of all the others at their current poses and takes the product of that match (the scan's information tempered by ogain) with a Gaussian round the filter's own pose (refineSigmaXY, refineSigmaYaw), so the consensus of all scans, not just the earlier ones each was matched to, places every scan; 0 = the best particle's own map (gmapping's)"),
    "refineSigmaXY": _p(0.05, "m", 1e-4, None, "map refinement: standard deviation of the prior round each filter pose in x and y (how far the refinement may move a scan)"),
    "refineSigmaYaw": _p(0.01, "rad", 1e-5, None, "map refinement: standard deviation of that prior in yaw"),
    "minimumMatchedBeams": _p(10, "", 0, None, "fewer endpoints near mapped obstacles than this: the scan is not matched, the particle follows odometry (open lawn)"),
    "seed": _p(0, "", 0, None, "random seed of the filter (reproducible runs)"),
}


@dataclass(frozen=True)
class SlamParams:
    particles: int = 30
    delta: float = 0.05
    maxUrange: float = 80.0
    maxRange: float = 0.0
    sigma: float = 0.05
    kernelSize: int = 1
    lstep: float = 0.05
    astep: float = 0.05
    iterations: int = 5
    lsigma: float = 0.075
    ogain: float = 3.0
    proposalGain: float = 0.0
    lskip: int = 0
    minimumScore: float = 0.0
    srr: float = 0.1
    srt: float = 0.2
    str: float = 0.1
    stt: float = 0.2
    linearUpdate: float = 1.0
    angularUpdate: float = 0.5
    temporalUpdate: float = -1.0
    resampleThreshold: float = 0.5
    llsamplerange: float = 0.01
    llsamplestep: float = 0.01
    lasamplerange: float = 0.005
    lasamplestep: float = 0.005
    xmin: float = -100.0
    ymin: float = -100.0
    xmax: float = 100.0
    ymax: float = 100.0
    occ_thresh: float = 0.25
    matchThreshold: float = 0.0
    matchMinimumHits: int = 2
    freeMargin: float = 0.0
    occMinimumHits: int = 1
    turnMaxTranslation: float = 0.0
    refineIterations: int = 0
    refineSigmaXY: float = 0.05
    refineSigmaYaw: float = 0.01
    minimumMatchedBeams: int = 10
    seed: int = 0

    def __post_init__(self):
        for f in fields(self):
            spec = SPEC[f.name]
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ParamError(f"parameter ~{f.name} must be a finite number, got {value!r}")
            if f.type in (int, "int") and int(value) != value:
                raise ParamError(f"parameter ~{f.name} must be an integer, got {value!r}")
            if spec["low"] is not None and value < spec["low"]:
                raise ParamError(f"parameter ~{f.name} must be >= {spec['low']}, got {value!r}")
            if spec["high"] is not None and value > spec["high"]:
                raise ParamError(f"parameter ~{f.name} must be <= {spec['high']}, got {value!r}")
        if self.xmin >= self.xmax or self.ymin >= self.ymax:
            raise ParamError("parameters ~xmin < ~xmax and ~ymin < ~ymax are required")

    @classmethod
    def from_params(cls, get):
        """``get(name, default)`` returns the parameter (e.g. ``rospy.get_param('~' + name, d)``)."""
        values = {}
        for f in fields(cls):
            value = get(f.name, f.default)
            if f.type in (int, "int") and isinstance(value, float) and value.is_integer():
                value = int(value)
            values[f.name] = value
        return cls(**values)

    def usable_range(self, scan_range_max):
        """(maxUrange, maxRange) for a scan, with gmapping's defaults from the scan's range_max."""
        max_range = self.maxRange if self.maxRange > 0 else scan_range_max
        return min(self.maxUrange, max_range), max_range

    @staticmethod
    def table():
        """Markdown rows: name | default | unit | meaning."""
        rows = ["| parameter | default | unit | meaning |", "| --- | --- | --- | --- |"]
        for name, spec in SPEC.items():
            rows.append(f"| `~{name}` | {spec['default']} | {spec['unit']} | {spec['doc']} |")
        return "\n".join(rows)
