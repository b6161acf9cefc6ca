"""Small units that exist only to exercise the engine in tests."""

from oisi_verif.cosim.registry import register_unit
from oisi_verif.cosim.unit import Input, Output, Parameter, Unit


@register_unit
class StepLogger(Unit):
    """Logs every (t, h, u) it is stepped with; y counts its steps."""

    type_name = "test.step_logger"
    u = Input(0.0)
    y = Output(0.0)
    feedthrough = {}
    state_attributes = ("log",)

    def setup(self, parameters):
        super().setup(parameters)
        self.log = []

    def do_step(self, t, h):
        self.log.append((t, h, self.u))
        self.y = self.y + 1.0


@register_unit
class NeedsInput(Unit):
    """An input without start value: it must be connected or given one."""

    type_name = "test.needs_input"
    u = Input()
    flag = Output(False, type="boolean")
    y = Output(0.0, unit="m")
    feedthrough = {}

    def do_step(self, t, h):
        self.y = self.u


@register_unit
class Exploder(Unit):
    """Raises at t >= t_fail, or returns NaN when nan is true."""

    type_name = "test.exploder"
    t_fail = Parameter(0.5, unit="s")
    nan = Parameter(False, type="boolean")
    y = Output(0.0)
    feedthrough = {}

    def do_step(self, t, h):
        if t + h > self.t_fail:
            if self.nan:
                self.y = float("nan")
                return True
            raise RuntimeError("boom")
        self.y = t + h
