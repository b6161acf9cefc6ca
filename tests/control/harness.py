"""Test harness: a compliant plane ("wall") unit and scenario builders for arm + sensor +
controller systems. Test-only: the real contact model is ``oisi.interface.contact``."""

import numpy as np

from oisi_verif.cosim.registry import register_unit
from oisi_verif.cosim.unit import Causality, Parameter, Unit, Vector

JOINTS = ("a1", "a2", "a3", "a4", "a5", "a6", "a7")
WRENCH = ("fx", "fy", "fz", "tx", "ty", "tz")


@register_unit
class SpringWall(Unit):
    """Linear spring-damper contact of the tool origin with the half-space z < z_wall, and
    optionally a lateral spring pulling the tool towards x_centre (stands for a guide
    surface). Wrench on the tool, world axes at the tool origin."""

    type_name = "tests.control.spring_wall"
    feedthrough = {}
    state_attributes = ()

    z_wall = Parameter(0.30, unit="m")
    k = Parameter(2e5, unit="N/m")
    c = Parameter(200.0, unit="N.s/m")
    k_lat = Parameter(0.0, unit="N/m", description="lateral spring while in contact")
    x_centre = Parameter(0.55, unit="m")
    pos = Vector(Causality.INPUT, "tool.pos", ("x", "y", "z"), 0.0, unit="m")
    twist = Vector(Causality.INPUT, "tool.twist", ("vx", "vy", "vz", "wx", "wy", "wz"), 0.0)
    wrench = Vector(Causality.OUTPUT, "wrench", WRENCH, 0.0)

    def initialize(self, t0):
        self.wrench = np.zeros(6)

    def do_step(self, t, h):
        p, tw = self.pos, self.twist
        d = self.z_wall - p[2]
        w = np.zeros(6)
        if d > 0:
            w[2] = max(0.0, self.k * d - self.c * tw[2])
            w[0] = self.k_lat * (self.x_centre - p[0])
        self.wrench = w
        return True


def connections(ctrl: str, wall: bool = False, sensor: bool = True):
    c = [{"from": f"arm.q.{j}", "to": f"ctrl.q.{j}"} for j in JOINTS]
    if ctrl == "impedance":
        c += [{"from": f"arm.dq.{j}", "to": f"ctrl.dq.{j}"} for j in JOINTS]
        c += [{"from": f"ctrl.tau.{j}", "to": f"arm.tau.{j}"} for j in JOINTS]
    else:
        c += [{"from": f"ctrl.q_d.{j}", "to": f"arm.q_d.{j}"} for j in JOINTS]
    if sensor:
        c += [{"from": f"arm.tool.quat.{k}", "to": f"ft.tool.quat.{k}"} for k in "wxyz"]
        c += [{"from": f"arm.tool.pos.{k}", "to": f"ft.tool.pos.{k}"} for k in "xyz"]
        c += [
            {"from": f"arm.tool.acc.{k}", "to": f"ft.tool.acc.{k}"}
            for k in ("ax", "ay", "az", "alx", "aly", "alz")
        ]
    if ctrl == "compliant":
        c += [{"from": f"ft.F_r.{w}", "to": f"ctrl.F_r.{w}"} for w in WRENCH]
    if wall:
        c += [{"from": f"arm.tool.pos.{k}", "to": f"wall.tool.pos.{k}"} for k in "xyz"]
        c += [
            {"from": f"arm.tool.twist.{k}", "to": f"wall.tool.twist.{k}"}
            for k in ("vx", "vy", "vz", "wx", "wy", "wz")
        ]
        c += [{"from": f"wall.wrench.{w}", "to": f"arm.wrench_ext.{w}"} for w in WRENCH]
        if sensor:
            c += [{"from": f"wall.wrench.{w}", "to": f"ft.wrench_c.{w}"} for w in WRENCH]
    return c


def scenario(
    ctrl: str,
    *,
    stop_time: float,
    ctrl_params=None,
    arm_params=None,
    wall_params=None,
    ft_params=None,
    record=(),
):
    units = {
        "arm": {
            "type": "oisi.arm.iiwa",
            "parameters": {
                "mode": "torque" if ctrl == "impedance" else "position",
                **(arm_params or {}),
            },
        },
        "ft": {"type": "oisi.arm.ft_sensor", "parameters": dict(ft_params or {})},
        "ctrl": {"type": f"oisi.control.{ctrl}", "parameters": dict(ctrl_params or {})},
    }
    wall = wall_params is not None
    if wall:
        units["wall"] = {"type": SpringWall.type_name, "parameters": dict(wall_params)}
    return {
        "name": f"test-{ctrl}",
        "system": {
            "step": 0.001,
            "stop_time": stop_time,
            "rollback": False,
            "units": units,
            "connections": connections(ctrl, wall),
            "record": list(record),
        },
    }
