"""The JSBSim aircraft definition of a rigid body driven by external loads (XML, English units).

:func:`aircraft_xml` writes a minimal aircraft: ``<metrics>``, ``<mass_balance>`` from our mass,
CG and inertia, no aerodynamics, no propulsion, optional ground contacts, one external force and
one external moment in body axes (``BODY`` frame) applied at the body reference point (the
origin of ``B``), whose components are properties the wrapper (``vortexhub.adapters.jsbsim``)
writes. JSBSim's structural frame (x aft, y right, z up, inches) has its origin at the body
reference point.

Units: SI outside, slug / ft / lbf / inch inside JSBSim. Every conversion factor is defined in
the block :class:`Units` below and nowhere else. Plain Python and numpy only: this module needs
neither the ``jsbsim`` package nor the bus.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

__all__ = ["FLAT_RADIUS_FT", "ExistingAircraft", "GroundContact", "RigidBody", "Units",
           "aircraft_xml", "prepare_aircraft"]


class Units:
    """The one place where SI meets JSBSim's English units (exact definitions)."""

    M_PER_FT = 0.3048
    M_PER_IN = 0.0254
    KG_PER_LB = 0.45359237
    G0 = 9.80665  # standard gravity [m/s^2], defines the pound-force
    N_PER_LBF = KG_PER_LB * G0
    KG_PER_SLUG = N_PER_LBF / M_PER_FT  # 1 slug = 1 lbf s^2 / ft
    KGM2_PER_SLUGFT2 = KG_PER_SLUG * M_PER_FT**2
    NM_PER_LBFFT = N_PER_LBF * M_PER_FT
    KGM3_PER_SLUGFT3 = KG_PER_SLUG / M_PER_FT**3
    N_PER_M_PER_LBF_PER_FT = N_PER_LBF / M_PER_FT
    # JSBSim turns a weight [lbf] into a mass [slug] with its own rounded constant.
    JSBSIM_SLUG_TO_LB = 32.174049


# The flat, non-rotating Earth: a sphere of radius 1e9 ft (48 Earth radii), no rotation, no J2,
# GM chosen for standard gravity at sea level. g varies by 2 h / R = 6.6e-7 per km of altitude;
# the ECEF coordinates keep 1.2e-7 ft resolution; the local vertical turns by 3.3e-6 rad per km.
FLAT_RADIUS_FT = 1.0e9


@dataclass(frozen=True)
class GroundContact:
    """A BOGEY contact point of JSBSim's ground reactions.

    Attributes
    ----------
    position_B : tuple of 3 float
        Contact point in B relative to the reference point [m].
    spring : float
        Spring coefficient [N/m].
    damping : float
        Damping coefficient [N s/m].
    static_friction, dynamic_friction : float
        Friction coefficients [1].
    """

    position_B: tuple[float, float, float]
    spring: float
    damping: float
    static_friction: float = 0.8
    dynamic_friction: float = 0.5


@dataclass(frozen=True)
class RigidBody:
    """What the generated aircraft definition is made of (SI).

    Attributes
    ----------
    mass : float
        Total mass [kg].
    inertia_B : (3, 3) array_like
        Inertia tensor about the CG in body axes [kg m^2]: ``J = ∫ (|r|^2 1 - r r^T) dm``, so the
        off-diagonal elements are minus the products of inertia (``J_xz = -∫ x z dm``).
    cg_B : tuple of 3 float
        CG relative to the body reference point, in B [m].
    ground_contacts : tuple of GroundContact
        Optional contact points.
    name : str
        Model name (the file stem).
    """

    mass: float
    inertia_B: tuple
    cg_B: tuple[float, float, float] = (0.0, 0.0, 0.0)
    ground_contacts: tuple[GroundContact, ...] = ()
    name: str = "vortexhub_body"

    def __post_init__(self) -> None:
        J = np.asarray(self.inertia_B, dtype=float)
        if J.shape != (3, 3):
            raise ValueError(f"inertia_B: expected a 3x3 tensor, got shape {J.shape}")
        if not (math.isfinite(self.mass) and self.mass > 0):
            raise ValueError(f"mass: expected a positive mass [kg], got {self.mass}")
        if not np.allclose(J, J.T, rtol=1e-12, atol=0.0):
            raise ValueError("inertia_B: the tensor is not symmetric")
        if np.linalg.eigvalsh(J).min() <= 0:
            raise ValueError("inertia_B: the tensor is not positive definite")


def _structural_in(p_B) -> tuple[float, float, float]:
    """A point of B [m] in JSBSim's structural frame (x aft, y right, z up) [in]."""
    x, y, z = (float(v) for v in p_B)
    return (-x / Units.M_PER_IN, y / Units.M_PER_IN, -z / Units.M_PER_IN)


def _loc(tag: str, p_B, name: str | None = None) -> str:
    x, y, z = _structural_in(p_B)
    attr = f' name="{name}"' if name else ""
    return (f'<{tag}{attr} unit="IN"><x>{x!r}</x><y>{y!r}</y><z>{z!r}</z></{tag}>')


def _flat_planet() -> str:
    """The ``<planet>`` of the flat Earth: a non-rotating sphere of radius
    :data:`FLAT_RADIUS_FT`, no J2, standard gravity at sea level."""
    gm = Units.G0 / Units.M_PER_FT * FLAT_RADIUS_FT**2
    return (f'<planet name="flat-nonrotating">'
            f'<semimajor_axis unit="FT">{FLAT_RADIUS_FT!r}</semimajor_axis>'
            f'<semiminor_axis unit="FT">{FLAT_RADIUS_FT!r}</semiminor_axis>'
            f'<rotation_rate unit="RAD/SEC">0.0</rotation_rate>'
            f'<GM unit="FT3/SEC2">{gm!r}</GM><J2>0.0</J2></planet>')


def aircraft_xml(body: RigidBody, earth: str) -> str:
    """The JSBSim aircraft definition of ``body`` (English units, written here only).

    Parameters
    ----------
    body : RigidBody
    earth : {'flat', 'wgs84'}
        ``flat`` adds a ``<planet>`` element: a non-rotating sphere of radius
        :data:`FLAT_RADIUS_FT` with standard gravity at sea level; ``wgs84`` keeps JSBSim's
        rotating WGS84 Earth with J2 gravity.
    """
    J = [[float(v) for v in row] for row in
         np.asarray(body.inertia_B, dtype=float) / Units.KGM2_PER_SLUGFT2]
    # JSBSim's default convention (negated_crossproduct_inertia="true") reads ixy, ixz, iyz and
    # builds J_B = [[ixx, -ixy, ixz], [-ixy, iyy, -iyz], [ixz, -iyz, izz]] in body axes.
    ixx, iyy, izz = J[0][0], J[1][1], J[2][2]
    ixy, ixz, iyz = -J[0][1], J[0][2], -J[1][2]
    weight_lb = body.mass / Units.KG_PER_SLUG * Units.JSBSIM_SLUG_TO_LB
    planet = ""
    if earth == "flat":
        planet = _flat_planet()
    elif earth != "wgs84":
        raise ValueError(f"earth = {earth!r}: expected 'flat' or 'wgs84'")
    contacts = []
    for i, c in enumerate(body.ground_contacts):
        contacts.append(
            f'<contact type="BOGEY" name="contact{i}">{_loc("location", c.position_B)}'
            f"<static_friction>{c.static_friction!r}</static_friction>"
            f"<dynamic_friction>{c.dynamic_friction!r}</dynamic_friction>"
            f"<rolling_friction>0.0</rolling_friction>"
            f'<spring_coeff unit="LBS/FT">{c.spring / Units.N_PER_M_PER_LBF_PER_FT!r}'
            f"</spring_coeff>"
            f'<damping_coeff unit="LBS/FT/SEC">{c.damping / Units.N_PER_M_PER_LBF_PER_FT!r}'
            f"</damping_coeff><max_steer unit=\"DEG\">0.0</max_steer>"
            f"<brake_group>NONE</brake_group><retractable>0</retractable></contact>")
    origin = (0.0, 0.0, 0.0)
    return f"""<?xml version="1.0"?>
<fdm_config name="{body.name}" version="2.0" release="ALPHA">
 <fileheader><author>vortexhub</author><description>rigid body driven by external loads
 </description></fileheader>
 {planet}
 <metrics>
  <wingarea unit="FT2">1.0</wingarea><wingspan unit="FT">1.0</wingspan>
  <chord unit="FT">1.0</chord>
  {_loc("location", origin, "AERORP")}
  {_loc("location", origin, "EYEPOINT")}
  {_loc("location", origin, "VRP")}
 </metrics>
 <mass_balance>
  <ixx unit="SLUG*FT2">{ixx!r}</ixx><iyy unit="SLUG*FT2">{iyy!r}</iyy>
  <izz unit="SLUG*FT2">{izz!r}</izz><ixy unit="SLUG*FT2">{ixy!r}</ixy>
  <ixz unit="SLUG*FT2">{ixz!r}</ixz><iyz unit="SLUG*FT2">{iyz!r}</iyz>
  <emptywt unit="LBS">{weight_lb!r}</emptywt>
  {_loc("location", body.cg_B, "CG")}
 </mass_balance>
 <ground_reactions>{"".join(contacts)}</ground_reactions>
 <propulsion/>
 <external_reactions>
  <force name="vh_force" frame="BODY" unit="LBS">
   {_loc("location", origin)}
   <direction><x>1</x><y>0</y><z>0</z></direction>
  </force>
  <moment name="vh_moment" frame="BODY" unit="LBSFT">
   <direction><x>1</x><y>0</y><z>0</z></direction>
  </moment>
 </external_reactions>
 <aerodynamics>
  <axis name="DRAG"/><axis name="SIDE"/><axis name="LIFT"/>
  <axis name="ROLL"/><axis name="PITCH"/><axis name="YAW"/>
 </aerodynamics>
</fdm_config>
"""


# ------------------------------------------------------------------ an existing JSBSim aircraft
_NAMED_POINTS = ("CG", "AERORP", "VRP", "EYEPOINT")
_IN_PER = {"IN": 1.0, "FT": 12.0, "M": 1.0 / Units.M_PER_IN, "CM": 0.01 / Units.M_PER_IN,
           "MM": 0.001 / Units.M_PER_IN}


@dataclass(frozen=True)
class ExistingAircraft:
    """An existing JSBSim aircraft flown under the bus loads.

    Attributes
    ----------
    folder : str or Path
        The aircraft folder (``<root>/aircraft/<name>``, holding ``<name>.xml``); the engines
        and systems it names are looked up in ``<root>/engine`` and ``<root>/systems``, as
        JSBSim does.
    reference : str or tuple of 3 float
        The body reference point (origin of B, where the bus loads act and the point whose
        position is published): a named location of the file (``CG``: the CG at load,
        ``AERORP``, ``VRP``, ``EYEPOINT``) or a point in JSBSim's structural frame [in]. The
        engine's vehicle geometry must use the same point.
    aero : bool
        Keep the aircraft's own aerodynamics (the bus loads add to them); False replaces its
        ``<aerodynamics>`` by empty axes, so the engine's loads are the only aerodynamics.
    name : str or None
        Model name (the file stem); default: the folder's name.
    """

    folder: str | Path
    reference: str | tuple[float, float, float] = "CG"
    aero: bool = True
    name: str | None = None

    @property
    def model(self) -> str:
        """The model name (file stem)."""
        return self.name or Path(self.folder).name


def _location_in(el) -> tuple[float, float, float]:
    """A ``<location>`` element in structural inches."""
    unit = (el.get("unit") or "IN").upper()
    if unit not in _IN_PER:
        raise ValueError(f"location unit {unit!r}: expected one of {', '.join(_IN_PER)}")
    return tuple(float(el.findtext(k, "0")) * _IN_PER[unit] for k in "xyz")


def prepare_aircraft(src: ExistingAircraft, root, earth: str) -> tuple[float, float, float]:
    """Copy an existing aircraft into the JSBSim root ``root`` and add the bus loads to it.

    Writes ``root/aircraft/<name>/`` (every file of the folder, its ``<name>.xml`` edited) and
    copies the source root's ``engine`` and ``systems`` folders: the run folder then holds what
    was flown. The edits: an ``<external_reactions>`` force ``vh_force`` (BODY frame, lbf) and
    moment ``vh_moment`` (lbf ft) at the reference point, appended to any the aircraft has;
    without ``aero``, empty aerodynamic axes; with ``earth = 'flat'``, the flat planet of
    :func:`aircraft_xml`.

    Returns
    -------
    tuple of 3 float
        The reference point in JSBSim's structural frame [in] (for ``reference: CG``: the
        file's CG location; JSBSim's CG at load, with point masses, is read after loading).

    Raises
    ------
    ValueError
        A missing folder or file, a file that is not a JSBSim aircraft, an unknown named
        reference point; the message names the file.
    """
    import shutil
    import xml.etree.ElementTree as ET

    folder, root = Path(src.folder), Path(root)
    xml = folder / f"{src.model}.xml"
    if not xml.is_file():
        raise ValueError(f"aircraft folder {folder}: no {xml.name} (a JSBSim aircraft folder "
                         "holds <name>.xml; give name: if the stem differs)")
    try:
        tree = ET.parse(xml)
    except ET.ParseError as exc:
        raise ValueError(f"{xml}: not valid XML ({exc})") from None
    fdm = tree.getroot()
    if fdm.tag != "fdm_config":
        raise ValueError(f"{xml}: not a JSBSim aircraft (root element <{fdm.tag}>, expected "
                         "<fdm_config>)")
    if isinstance(src.reference, str):
        key = src.reference.upper()
        if key not in _NAMED_POINTS:
            raise ValueError(f"reference {src.reference!r}: expected one of "
                             f"{', '.join(_NAMED_POINTS)} or a structural point [in]")
        where = "mass_balance" if key == "CG" else "metrics"
        el = fdm.find(f"{where}/location[@name='{key}']")
        if el is None:
            raise ValueError(f"{xml}: no <location name=\"{key}\"> in <{where}>")
        ref = _location_in(el)
    else:
        ref = tuple(float(v) for v in src.reference)
    ext = fdm.find("external_reactions")
    if ext is None:
        ext = ET.SubElement(fdm, "external_reactions")
    x, y, z = ref
    loc = f'<location unit="IN"><x>{x!r}</x><y>{y!r}</y><z>{z!r}</z></location>'
    ext.append(ET.fromstring(f'<force name="vh_force" frame="BODY" unit="LBS">{loc}'
                             "<direction><x>1</x><y>0</y><z>0</z></direction></force>"))
    ext.append(ET.fromstring('<moment name="vh_moment" frame="BODY" unit="LBSFT"><direction>'
                             "<x>1</x><y>0</y><z>0</z></direction></moment>"))
    if not src.aero:
        aero = fdm.find("aerodynamics")
        if aero is not None:
            fdm.remove(aero)
        fdm.append(ET.fromstring("<aerodynamics>" + "".join(
            f'<axis name="{a}"/>' for a in ("DRAG", "SIDE", "LIFT", "ROLL", "PITCH", "YAW"))
            + "</aerodynamics>"))
    if earth == "flat":
        for old in fdm.findall("planet"):
            fdm.remove(old)
        fdm.insert(1, ET.fromstring(_flat_planet()))
    dst = root / "aircraft" / src.model
    shutil.copytree(folder, dst, dirs_exist_ok=True)
    tree.write(dst / xml.name, encoding="unicode", xml_declaration=True)
    for sub in ("engine", "systems"):
        if (folder.parent.parent / sub).is_dir():
            shutil.copytree(folder.parent.parent / sub, root / sub, dirs_exist_ok=True)
    return ref
