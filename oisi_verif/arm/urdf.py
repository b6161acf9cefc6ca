"""Write the URDF of the KUKA LBR iiwa 14 R820 with the F/T sensor and the active interface.

The committed file ``data/iiwa14.urdf`` is ``urdf_xml(DEFAULT_SPEC)`` (a test checks that
they agree); other specs (the "tuned" mass set, another payload) are built from XML
strings with :func:`urdf_xml`. The numbers and their sources are in
:mod:`oisi_verif.arm.iiwa14_data`.

Chain: ``link_0`` (base) -A1..A7-> ``link_7`` -fixed-> ``flange`` -fixed-> ``ft_sensor_body``
(sensor mass) -fixed-> ``ft_sensor`` (measuring plane) -fixed-> ``active_interface``
(1 kg) -fixed-> ``tool`` (mating face). Pinocchio merges the fixed links into ``link_7``
and keeps each of them as a frame.
"""

from __future__ import annotations

from pathlib import Path

from .iiwa14_data import (
    DEFAULT_SPEC,
    FLANGE_OFFSET,
    JOINT_AXES,
    JOINT_OFFSETS,
    TAU_MAX,
    ArmSpec,
    Cylinder,
)

__all__ = ["urdf_xml", "URDF_PATH", "write_default_urdf"]

URDF_PATH = Path(__file__).with_name("data") / "iiwa14.urdf"


def _f(x: float) -> str:
    return f"{x:.10g}"


def _inertial(c: Cylinder, z0: float = 0.0) -> str:
    if c.mass == 0.0:
        return ""  # a massless link (e.g. the interface when a contact model carries it)
    ixx, iyy, izz = c.inertia_com
    return (
        f"    <inertial>\n"
        f'      <origin xyz="0 0 {_f(z0 + c.com_z)}" rpy="0 0 0"/>\n'
        f'      <mass value="{_f(c.mass)}"/>\n'
        f'      <inertia ixx="{_f(ixx)}" ixy="0" ixz="0" iyy="{_f(iyy)}" iyz="0" '
        f'izz="{_f(izz)}"/>\n'
        f"    </inertial>\n"
    )


def _fixed(name: str, parent: str, child: str, z: float) -> str:
    return (
        f'  <joint name="{name}" type="fixed">\n'
        f'    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
        f'    <origin xyz="0 0 {_f(z)}" rpy="0 0 0"/>\n  </joint>\n'
    )


def urdf_xml(spec: ArmSpec = DEFAULT_SPEC) -> str:
    """The URDF text for ``spec`` (SI units, angles in rad)."""
    cyl = spec.link_cylinders()
    out = [
        '<?xml version="1.0"?>\n',
        "<!-- KUKA LBR iiwa 14 R820 + 6-axis F/T sensor + OISI active interface.\n"
        "     Written by oisi_verif.arm.urdf from oisi_verif.arm.iiwa14_data (published\n"
        f'     kinematics and limits; link masses: "{spec.mass_set}" set; inertias ASSUMED:\n'
        "     solid cylinders of the link size on the arm axis, see iiwa14_data). -->\n",
        '<robot name="iiwa14_oisi">\n',
        '  <link name="link_0"/>  <!-- base, fixed to the floor: no dynamics -->\n',
    ]
    parent = "link_0"
    for i in range(7):
        link = f"link_{i + 1}"
        ax = " ".join(_f(a) for a in JOINT_AXES[i])
        out.append(
            f'  <joint name="A{i + 1}" type="revolute">\n'
            f'    <parent link="{parent}"/>\n    <child link="{link}"/>\n'
            f'    <origin xyz="0 0 {_f(JOINT_OFFSETS[i])}" rpy="0 0 0"/>\n'
            f'    <axis xyz="{ax}"/>\n'
            f'    <limit lower="{_f(spec.q_min[i])}" upper="{_f(spec.q_max[i])}" '
            f'effort="{_f(TAU_MAX[i])}" velocity="{_f(spec.dq_max[i])}"/>\n'
            f"  </joint>\n"
        )
        out.append(f'  <link name="{link}">\n{_inertial(cyl[i])}  </link>\n')
        parent = link
    tool = spec.tool
    out.append(_fixed("flange_joint", "link_7", "flange", FLANGE_OFFSET))
    out.append('  <link name="flange"/>\n')
    out.append(_fixed("ft_sensor_mount", "flange", "ft_sensor_body", 0.0))
    out.append(f'  <link name="ft_sensor_body">\n{_inertial(tool.sensor)}  </link>\n')
    out.append(_fixed("ft_sensor_joint", "ft_sensor_body", "ft_sensor", tool.sensor.height))
    out.append('  <link name="ft_sensor"/>  <!-- measuring plane of the F/T sensor -->\n')
    out.append(_fixed("interface_mount", "ft_sensor", "active_interface", 0.0))
    out.append(f'  <link name="active_interface">\n{_inertial(tool.interface)}  </link>\n')
    out.append(_fixed("tool_joint", "active_interface", "tool", tool.tool_offset))
    out.append('  <link name="tool"/>  <!-- mating face of the active interface, z out -->\n')
    out.append("</robot>\n")
    return "".join(out)


def write_default_urdf(path: Path = URDF_PATH) -> Path:
    """(Re)write the committed URDF from the default spec."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(urdf_xml(DEFAULT_SPEC))
    return path
