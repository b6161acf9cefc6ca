"""SSP 1.0 packages of scenarios: ``export_ssp`` (``oisi-verif ssp export``) and
``load_ssp_scenario`` (``oisi-verif simulate system.ssp``).

The package (a zip) holds::

    SystemStructure.ssd     the system: one ssd:Component per unit (source
                            resources/<model identifier>.fmu, its connectors and its
                            parameter values as inline ssd:ParameterBindings/ssv), the
                            connections (ssc:LinearTransformation for gain/offset), the
                            default experiment and, as annotations, libcosim's fixed-step
                            algorithm (com.opensimulationplatform) and the run settings
                            the SSD has no place for (step multiples, record, events,
                            stop rule, algorithm; org.oisi-verif.scenario, YAML)
    resources/*.fmu         the FMUs of the scenario's unit types (FMUs a scenario names
                            by path are copied as they are)

Parameter values are the scenario's, after its named parameters and bindings are
resolved to unit parameters (``simulate``'s nominal run), in SI units.
"""

from __future__ import annotations

import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path
from typing import Any

import yaml

from ..cosim.registry import get_unit_class
from ..cosim.scenario import apply_overrides, load_scenario, unit_step_multiple
from ..cosim.simulate import resolve_overrides
from ..cosim.variables import Causality, VarType
from ..errors import ConfigError

__all__ = ["export_ssp", "load_ssp_scenario"]

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}
for _p, _u in NS.items():
    ET.register_namespace(_p, _u)
OISI_ANNOTATION = "org.oisi-verif.scenario"
_SSC_TYPE = {
    VarType.REAL: "Real",
    VarType.INTEGER: "Integer",
    VarType.BOOLEAN: "Boolean",
    VarType.STRING: "String",
}
_RUN_KEYS = (
    "algorithm",
    "rollback",
    "max_halvings",
    "record",
    "record_every",
    "events",
    "stop_when",
    "order",
)


def _q(prefix: str, tag: str) -> str:
    return f"{{{NS[prefix]}}}{tag}"


def _value_text(t: VarType, value: Any) -> str:
    if t is VarType.BOOLEAN:
        return "true" if value else "false"
    if t is VarType.REAL:
        return repr(float(value))
    return str(value)


def export_ssp(
    scenario: str | Path, output: str | Path, *, fmu_dir: str | Path | None = None
) -> Path:
    """Write the scenario file ``scenario`` as the SSP package ``output``."""
    from .backend import fmu_path_for
    from .export import build_fmu
    from .slave import model_identifier

    scn = load_scenario(scenario)
    scn = apply_overrides(scn, resolve_overrides(scn, {}))
    sysm = scn.system_spec
    src = scn.source
    root = ET.Element(_q("ssd", "SystemStructureDescription"), {"version": "1.0", "name": scn.name})
    system = ET.SubElement(root, _q("ssd", "System"), {"name": scn.name})
    elements = ET.SubElement(system, _q("ssd", "Elements"))
    fmus: dict[str, Path] = {}
    step_multiples = {}
    for uname, spec in sysm["units"].items():
        fld = f"system.units.{uname}"
        if "fmu" in spec:
            from ..cosim.fmu import FmuUnit

            p = Path(spec["fmu"])
            p = p if p.is_absolute() else scn.base_dir / p
            unit = FmuUnit(uname, p)
            variables = unit.variables
            unit.terminate()
            member = f"resources/{p.name}"
        else:
            cls = get_unit_class(spec["type"], source=src, field=f"{fld}.type")
            variables = cls.variables
            ident = model_identifier(cls.type_name)
            if fmu_dir is not None:
                p = Path(fmu_dir) / f"{ident}.fmu"
                if not p.exists():
                    p = build_fmu(cls.type_name, fmu_dir)
            else:
                p = fmu_path_for(cls)
            member = f"resources/{ident}.fmu"
        fmus[member] = p
        k = unit_step_multiple(spec, float(sysm["step"]), src, fld)
        if k != 1:
            step_multiples[uname] = k
        comp = ET.SubElement(
            elements,
            _q("ssd", "Component"),
            {"name": uname, "type": "application/x-fmu-sharedlibrary", "source": member},
        )
        conns = ET.SubElement(comp, _q("ssd", "Connectors"))
        by_name = {v.name: v for v in variables}
        for v in variables:
            if v.causality is Causality.LOCAL:
                continue
            c = ET.SubElement(
                conns, _q("ssd", "Connector"), {"name": v.name, "kind": v.causality.value}
            )
            ET.SubElement(
                c,
                _q("ssc", _SSC_TYPE[v.type]),
                {"unit": v.unit} if v.unit and v.type is VarType.REAL else {},
            )
        params = spec.get("parameters") or {}
        if params:
            pb = ET.SubElement(
                ET.SubElement(comp, _q("ssd", "ParameterBindings")), _q("ssd", "ParameterBinding")
            )
            pv = ET.SubElement(pb, _q("ssd", "ParameterValues"))
            ps = ET.SubElement(
                pv, _q("ssv", "ParameterSet"), {"version": "1.0", "name": f"{uname}-parameters"}
            )
            plist = ET.SubElement(ps, _q("ssv", "Parameters"))
            for pname, value in params.items():
                var = by_name.get(pname)
                if var is None or var.causality is not Causality.PARAMETER:
                    raise ConfigError(
                        f"'{pname}' is not a parameter of {uname}",
                        source=src,
                        field=f"{fld}.parameters.{pname}",
                    )
                el = ET.SubElement(
                    ET.SubElement(plist, _q("ssv", "Parameter"), {"name": pname}),
                    _q("ssv", _SSC_TYPE[var.type]),
                    {"value": _value_text(var.type, value)},
                )
                if var.unit and var.type is VarType.REAL:
                    el.set("unit", var.unit)
    connections = ET.SubElement(system, _q("ssd", "Connections"))
    for c in sysm.get("connections") or []:
        su, sv = c["from"].split(".", 1)
        du, dv = c["to"].split(".", 1)
        el = ET.SubElement(
            connections,
            _q("ssd", "Connection"),
            {"startElement": su, "startConnector": sv, "endElement": du, "endConnector": dv},
        )
        gain, offset = float(c.get("gain", 1.0)), float(c.get("offset", 0.0))
        if gain != 1.0 or offset != 0.0:
            ET.SubElement(
                el,
                _q("ssc", "LinearTransformation"),
                {"factor": repr(gain), "offset": repr(offset)},
            )
    step = float(sysm["step"])
    anns = ET.SubElement(root, _q("ssd", "Annotations"))
    osp = ET.SubElement(anns, _q("ssc", "Annotation"), {"type": "com.opensimulationplatform"})
    algo = ET.SubElement(osp, _q("osp", "Algorithm"))
    ET.SubElement(algo, _q("osp", "FixedStepAlgorithm"), {"baseStepSize": repr(step)})
    run = {k: sysm[k] for k in _RUN_KEYS if k in sysm}
    run["step"] = step
    if step_multiples:
        run["step_multiples"] = step_multiples
    oisi = ET.SubElement(anns, _q("ssc", "Annotation"), {"type": OISI_ANNOTATION})
    oisi.text = yaml.safe_dump(run, sort_keys=False)
    ET.SubElement(
        root,
        _q("ssd", "DefaultExperiment"),
        {
            "startTime": repr(float(sysm.get("start_time", 0.0))),
            "stopTime": repr(float(sysm["stop_time"])),
        },
    )
    # schema order: System, Enumerations, Units, DefaultExperiment, Annotations
    root.remove(anns)
    root.append(anns)
    ET.indent(root)
    out = Path(output)
    out.parent.mkdir(parents=True, exist_ok=True)
    part = out.with_suffix(out.suffix + ".part")
    with zipfile.ZipFile(part, "w", zipfile.ZIP_DEFLATED) as zf:
        zf.writestr(
            "SystemStructure.ssd", ET.tostring(root, encoding="UTF-8", xml_declaration=True)
        )
        for member, path in fmus.items():
            zf.write(path, member)
    part.replace(out)
    return out


def load_ssp_scenario(path: str | Path, *, extract_to: str | Path | None = None) -> dict:
    """Read an SSP package (or an extracted folder) into a scenario mapping whose units are
    the package's FMUs (``fmu:`` absolute paths), for ``simulate``.

    The package is extracted to ``extract_to`` (default: a new temporary folder, left for
    the FMUs to be loaded from).
    """
    p = Path(path)
    src = str(p)
    if p.is_dir():
        folder = p
    else:
        if not zipfile.is_zipfile(p):
            raise ConfigError("not an SSP package (not a zip archive)", source=src)
        folder = Path(extract_to) if extract_to else Path(tempfile.mkdtemp(prefix="oisi-ssp-"))
        with zipfile.ZipFile(p) as zf:
            zf.extractall(folder)
    ssd = folder / "SystemStructure.ssd"
    if not ssd.exists():
        raise ConfigError("the package has no SystemStructure.ssd", source=src)
    try:
        root = ET.parse(ssd).getroot()
    except ET.ParseError as exc:
        raise ConfigError(f"SystemStructure.ssd is not valid XML: {exc}", source=src) from None
    system = root.find("ssd:System", NS)
    if system is None:
        raise ConfigError("SystemStructure.ssd has no ssd:System", source=src, field="System")
    run: dict[str, Any] = {}
    for ann in root.iterfind("ssd:Annotations/ssc:Annotation", NS):
        if ann.get("type") == OISI_ANNOTATION:
            run = yaml.safe_load(ann.text or "") or {}
    step = run.pop("step", None)
    if step is None:
        fs = root.find("ssd:Annotations/ssc:Annotation/osp:Algorithm/osp:FixedStepAlgorithm", NS)
        if fs is None:
            raise ConfigError(
                "no step size (neither oisi-verif nor OSP annotation)",
                source=src,
                field="Annotations",
            )
        step = float(fs.get("baseStepSize"))
    multiples = run.pop("step_multiples", {}) or {}
    units: dict[str, Any] = {}
    for comp in system.iterfind("ssd:Elements/ssd:Component", NS):
        name = comp.get("name")
        fmu = (folder / comp.get("source", "")).resolve()
        if not fmu.exists():
            raise ConfigError(
                f"component {name}: {comp.get('source')} is not in the package",
                source=src,
                field=f"Elements.{name}",
            )
        params = {}
        for par in comp.iterfind(
            "ssd:ParameterBindings/ssd:ParameterBinding/"
            "ssd:ParameterValues/ssv:ParameterSet/ssv:Parameters/"
            "ssv:Parameter",
            NS,
        ):
            el = par[0]
            kind = el.tag.split("}")[1]
            text = el.get("value")
            params[par.get("name")] = (
                float(text)
                if kind == "Real"
                else int(text)
                if kind == "Integer"
                else text == "true"
                if kind == "Boolean"
                else text
            )
        spec: dict[str, Any] = {"fmu": str(fmu), "parameters": params}
        if name in multiples:
            spec["step_multiple"] = multiples[name]
        units[name] = spec
    connections = []
    for c in system.iterfind("ssd:Connections/ssd:Connection", NS):
        entry = {
            "from": f"{c.get('startElement')}.{c.get('startConnector')}",
            "to": f"{c.get('endElement')}.{c.get('endConnector')}",
        }
        lt = c.find("ssc:LinearTransformation", NS)
        if lt is not None:
            entry["gain"] = float(lt.get("factor", 1.0))
            entry["offset"] = float(lt.get("offset", 0.0))
        connections.append(entry)
    de = root.find("ssd:DefaultExperiment", NS)
    sysm: dict[str, Any] = {
        "step": float(step),
        "start_time": float(de.get("startTime", 0.0)) if de is not None else 0.0,
        "stop_time": float(de.get("stopTime")) if de is not None and de.get("stopTime") else 1.0,
        "units": units,
        "connections": connections,
    }
    sysm.update(run)
    return {"name": root.get("name", p.stem), "system": sysm}
