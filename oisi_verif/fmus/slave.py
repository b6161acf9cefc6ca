"""The one generic pythonfmu slave: an oisi-verif unit behind the FMI 2.0 co-simulation API.

This module runs *inside* the FMU (the FMU's Python script subclasses ``UnitSlave`` and
names the unit type); ``export.py`` builds the FMUs. Everything the FMU exposes comes
from the unit class's own declarations (``Unit.variables``), so nothing is listed twice:

- causality parameter/input/output/local -> the same FMI 2.0 causality;
- type real/integer/boolean/string -> Real/Integer/Boolean/String;
- variability: parameters ``fixed`` or ``tunable`` as declared (default fixed), reals
  ``continuous``, others ``discrete``; unit (a ``UnitDefinitions`` entry per SI unit
  string), start value (parameters and inputs) and description;
- value reference = the variable's index in ``unit.v``; names are the unit's own, dotted
  names (``tool.pos.x``) are FMI structured names.

Life cycle (FMI call -> unit call)::

    fmi2Instantiate                  UnitClass(instance_name); values at their starts
    fmi2Set* (parameters, inputs)    written into unit.v
    fmi2SetupExperiment(t0)          t0 kept
    fmi2EnterInitializationMode      nothing (parameters may still be set in it)
    fmi2ExitInitializationMode       unit.setup(all parameter values); unit.initialize(t0)
    fmi2DoStep(t, h)                 unit.do_step(t, h); False -> fmi2Discard
    fmi2Get* after fmi2Set* of an    unit.update_outputs(t) first (units with direct
      input (feed-through units)       feed-through only), so outputs match the inputs
    fmi2Terminate                    unit.terminate()

``setup`` runs at *exit* of initialization mode because FMI lets the importer set
parameters until then; the master of this project calls ``setup`` and ``initialize``
before it transfers any input, and an importer that sets inputs in initialization mode
gets them into ``initialize`` (FMI's semantics).

FMU state (``fmi2GetFMUstate``/``fmi2SetFMUstate``) is the unit's own ``get_state()``
(its values *and* its internal ``state_attributes``), not pythonfmu's default (which
would save the registered variables only); serialisation is ``pickle``.
"""

from __future__ import annotations

import ctypes
import pickle
import sys
from typing import Any, ClassVar

from pythonfmu import Fmi2Slave
from pythonfmu.enums import Fmi2Causality, Fmi2Variability
from pythonfmu.variables import Boolean, Integer, Real, String

from ..cosim.registry import get_unit_class
from ..cosim.unit import Unit
from ..cosim.variables import Causality, VarType

__all__ = ["UnitSlave", "model_identifier"]

_FMI_CLASS = {
    VarType.REAL: Real,
    VarType.INTEGER: Integer,
    VarType.BOOLEAN: Boolean,
    VarType.STRING: String,
}
_FMI_CAUSALITY = {
    Causality.PARAMETER: Fmi2Causality.parameter,
    Causality.INPUT: Fmi2Causality.input,
    Causality.OUTPUT: Fmi2Causality.output,
    Causality.LOCAL: Fmi2Causality.local,
}

_XSD_SPECIAL = {"nan": "NaN", "inf": "INF", "-inf": "-INF"}


def model_identifier(type_name: str) -> str:
    """FMI model identifier (a C identifier and file name) of a unit type:
    ``oisi.interface.contact`` -> ``oisi_interface_contact``."""
    return "".join(c if c.isalnum() else "_" for c in type_name)


def _prepay_module_reference(module_name: str) -> None:
    """Give the FMU script's module dict one extra reference, for the next instantiation.

    pythonfmu 0.7's loader (``findClass`` in its C++ library) releases one reference to
    the script module's ``__dict__`` that it does not own, on every instantiation. A
    script whose dict has no other referents (ours defines no function, so no
    ``__globals__`` points at it) loses its dict at the first instantiation: the module
    then shows as ``<module '?'>``, its dict's memory is reused (seen holding the
    constructor's keyword arguments) and the next instantiation fails with "module has no
    attribute <class>", or worse. The script pre-pays one reference when it is imported
    (``guard_module``) and every instantiation pays the next one here. Should pythonfmu
    stop releasing it, this leaks one reference per instance on a small dict: harmless.
    """
    module = sys.modules.get(module_name)
    g = getattr(module, "__dict__", None)
    if g is None or g.get("__name__") != module_name:
        raise RuntimeError(f"FMU script module {module_name!r} was corrupted by the loader")
    ctypes.pythonapi.Py_IncRef(ctypes.py_object(g))


def guard_module(g: dict) -> None:
    """Called by the FMU script with ``globals()`` when imported: the pre-paid reference
    for the first instantiation (see ``_prepay_module_reference``)."""
    ctypes.pythonapi.Py_IncRef(ctypes.py_object(g))


class UnitSlave(Fmi2Slave):
    """A registered unit as a pythonfmu slave; subclasses set ``unit_type`` only."""

    unit_type: ClassVar[str] = ""
    author = "oisi-verif"

    def __init__(self, **kwargs):
        _prepay_module_reference(type(self).__module__)
        super().__init__(**kwargs)
        cls = get_unit_class(self.unit_type)
        self.description = (cls.__doc__ or cls.__name__).strip().splitlines()[0]
        self.unit: Unit = cls(self.instance_name)
        self._t = 0.0
        self._set_up = False
        self._dirty = False
        self._has_ft = self.unit.has_feedthrough
        by_type: dict[VarType, set[int]] = {t: set() for t in VarType}
        inputs: set[int] = set()
        v = self.unit.v
        for var in cls.variables:
            i = var.index
            by_type[var.type].add(i)
            if var.causality is Causality.INPUT:
                inputs.add(i)
            variability = Fmi2Variability[var.default_variability]
            fmi_var = _FMI_CLASS[var.type](
                var.name,
                causality=_FMI_CAUSALITY[var.causality],
                variability=variability,
                description=var.description or None,
                getter=lambda i=i: v[i],
                setter=lambda x, i=i: v.__setitem__(i, x),
            )
            self.register_variable(fmi_var, nested=False)
        self._by_type = {t: frozenset(s) for t, s in by_type.items()}
        self._inputs = frozenset(inputs)

    # -------------------------------------------------------------- life cycle
    def setup_experiment(self, start_time, stop_time=None, tolerance=None):
        self._t = float(start_time)

    def exit_initialization_mode(self):
        u = self.unit
        params = {
            var.name: u.v[var.index] for var in u.variables if var.causality is Causality.PARAMETER
        }
        u.setup(params)
        u.initialize(self._t)
        self._set_up = True
        self._dirty = False

    def do_step(self, current_time, step_size):
        ok = self.unit.do_step(current_time, step_size)
        if ok is False:
            return False  # pythonfmu answers fmi2Discard
        self._t = current_time + step_size
        self._dirty = False  # the inputs set before the step were the step's inputs
        return True

    def terminate(self):
        self.unit.terminate()

    # ------------------------------------------------------------------ values
    def _get(self, vrs, t: VarType, conv):
        if self._dirty:
            self._dirty = False
            self.unit.update_outputs(self._t)
        ok = self._by_type[t]
        v = self.unit.v
        out = []
        for vr in vrs:
            if vr not in ok:
                raise TypeError(f"valueReference {vr} is not of type {t.value}")
            out.append(conv(v[vr]))
        return out

    def _set(self, vrs, values, t: VarType, conv):
        ok = self._by_type[t]
        v = self.unit.v
        for vr, x in zip(vrs, values):
            if vr not in ok:
                raise TypeError(f"valueReference {vr} is not of type {t.value}")
            v[vr] = conv(x)
            if self._has_ft and self._set_up and vr in self._inputs:
                self._dirty = True

    def get_real(self, vrs):
        return self._get(vrs, VarType.REAL, float)

    def get_integer(self, vrs):
        return self._get(vrs, VarType.INTEGER, int)

    def get_boolean(self, vrs):
        return self._get(vrs, VarType.BOOLEAN, bool)

    def get_string(self, vrs):
        return self._get(vrs, VarType.STRING, str)

    def set_real(self, vrs, values):
        self._set(vrs, values, VarType.REAL, float)

    def set_integer(self, vrs, values):
        self._set(vrs, values, VarType.INTEGER, int)

    def set_boolean(self, vrs, values):
        self._set(vrs, values, VarType.BOOLEAN, bool)

    def set_string(self, vrs, values):
        self._set(vrs, values, VarType.STRING, str)

    # ------------------------------------------------------------------- state
    def _get_fmu_state(self) -> dict[str, Any]:
        return {
            "unit": self.unit.get_state(),
            "t": self._t,
            "set_up": self._set_up,
            "dirty": self._dirty,
        }

    def _set_fmu_state(self, state: dict[str, Any]) -> None:
        self.unit.set_state(state["unit"])
        self._t = state["t"]
        self._set_up = state["set_up"]
        self._dirty = state["dirty"]

    @staticmethod
    def _fmu_state_to_bytes(state: dict[str, Any]) -> bytes:
        return pickle.dumps(state, protocol=pickle.HIGHEST_PROTOCOL)

    @staticmethod
    def _fmu_state_from_bytes(state: bytes) -> dict[str, Any]:
        return pickle.loads(state)

    # ------------------------------------------------------- model description
    def to_xml(self, model_options=None):
        """pythonfmu's description plus units, ``UnitDefinitions`` and the model
        structure from the unit's feed-through map (pythonfmu would declare every output
        dependent on every input)."""
        from xml.etree.ElementTree import Element, SubElement

        root = super().to_xml(model_options or {})
        u = self.unit
        units = []
        mvs = root.find("ModelVariables")
        for var, sv in zip(u.variables, mvs):
            real = sv.find("Real")
            if real is not None and real.get("start") in _XSD_SPECIAL:
                # a NaN start is a unit's "derive it" sentinel; xs:double spells it NaN
                real.set("start", _XSD_SPECIAL[real.get("start")])
            if var.unit and var.type is VarType.REAL:
                real.set("unit", var.unit)
                if var.unit not in units:
                    units.append(var.unit)
        if units:
            ud = Element("UnitDefinitions")
            for name in units:
                SubElement(ud, "Unit", name=name)
            # schema order: CoSimulation, UnitDefinitions, TypeDefinitions, LogCategories
            root.insert(list(root).index(root.find("CoSimulation")) + 1, ud)
        structure = root.find("ModelStructure")
        for child in list(structure):
            structure.remove(child)
        ft = u.feedthrough_map()
        outputs = [var for var in u.variables if var.causality is Causality.OUTPUT]
        if outputs:
            node = SubElement(structure, "Outputs")
            for var in outputs:
                deps = " ".join(str(u.index_of(n) + 1) for n in ft[var.name])
                SubElement(node, "Unknown", index=str(var.index + 1), dependencies=deps)
            node = SubElement(structure, "InitialUnknowns")
            for var in outputs:
                SubElement(node, "Unknown", index=str(var.index + 1))
        return root
