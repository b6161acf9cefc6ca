"""A unit with poses, geometry and discrete outputs, to exercise the MCAP observer."""

import math

from oisi_verif.cosim import scene
from oisi_verif.cosim.registry import register_unit
from oisi_verif.cosim.unit import Causality, Output, Parameter, Unit, Vector


@register_unit
class Spinner(Unit):
    """A tool frame on a circle of radius r [m] in the world xy plane, turning about z at
    omega [rad/s] (its x axis points outward), and a tip frame fixed in the tool frame at
    (tip_offset, 0, 0). ``quadrant`` counts quarter turns (integer), ``facing_x`` is true
    while the tool's x axis has a positive world-x component (cos(omega t) > 0)."""

    type_name = "test.evidence_spinner"
    r = Parameter(0.1, unit="m", description="radius of the circle")
    omega = Parameter(2.0 * math.pi, unit="rad/s", description="turn rate")
    tip_offset = Parameter(0.05, unit="m", description="tip position in the tool frame")
    tool_pos = Vector(
        Causality.OUTPUT,
        "tool.pos",
        ("x", "y", "z"),
        0.0,
        unit="m",
        description="tool position in world",
    )
    tool_quat = Vector(
        Causality.OUTPUT,
        "tool.quat",
        ("w", "x", "y", "z"),
        (1.0, 0, 0, 0),
        unit="1",
        description="tool orientation in world",
    )
    tip_pos = Vector(
        Causality.OUTPUT,
        "tip.pos",
        ("x", "y", "z"),
        0.0,
        unit="m",
        description="tip position in the tool frame",
    )
    tip_quat = Vector(
        Causality.OUTPUT,
        "tip.quat",
        ("w", "x", "y", "z"),
        (1.0, 0, 0, 0),
        unit="1",
        description="tip orientation in the tool frame",
    )
    quadrant = Output(0, type="integer", description="completed quarter turns")
    facing_x = Output(True, type="boolean", description="tool x axis towards world +x")
    frame_parents = {"tip": "{unit}/tool"}
    feedthrough = {}
    state_attributes = ()

    def _set(self, t):
        a = self.omega * t
        self.tool_pos = (self.r * math.cos(a), self.r * math.sin(a), 0.0)
        self.tool_quat = (math.cos(a / 2), 0.0, 0.0, math.sin(a / 2))
        self.tip_pos = (self.tip_offset, 0.0, 0.0)
        self.quadrant = int(math.floor(a / (math.pi / 2) + 1e-9))
        self.facing_x = math.cos(a) > 1e-12

    def initialize(self, t0):
        self._set(t0)

    def do_step(self, t, h):
        self._set(t + h)

    def scene_entities(self, t):
        grey = scene.rgba(0.7, 0.7, 0.7)
        return [
            scene.entity(f"{self.name}/tool", "disk", cylinders=[scene.cylinder(0.04, 0.01, grey)]),
            scene.entity(
                "world",
                "circle",
                lines=[
                    scene.line_loop(
                        [
                            (
                                self.r * math.cos(k * math.pi / 8),
                                self.r * math.sin(k * math.pi / 8),
                                0.0,
                            )
                            for k in range(16)
                        ],
                        scene.rgba(0, 0.5, 1),
                    )
                ],
            ),
        ]


def spinner_scenario(stop_time=0.9, step=0.01, exploder_at=None):
    units = {"body": {"type": "test.evidence_spinner"}}
    if exploder_at is not None:
        units["bomb"] = {"type": "test.exploder", "parameters": {"t_fail": exploder_at}}
    return {"name": "spinner", "system": {"step": step, "stop_time": stop_time, "units": units}}
