"""Reading and checking a valve-train file (``data/valvetrain.json``) into a ValveTrain.

:func:`load_valvetrain` reads the file, :func:`train_from_dict` checks the data and builds the
:class:`vtlib.model.ValveTrain`. Every number sits under a key with its unit and every object
holding numbers names its source (:func:`_check_units_and_sources`); then one reader per kind
of object (material, section, node, element, connection, lumped mass, roles, valve spring,
damping, environment, cam tappet) checks its values. Each reader takes its raw object through
:func:`_object`, named by its kind, the one place for what holds for every object of a kind.
Errors are ``ValueError`` naming the file, the entry, the value and what is valid.
"""

from __future__ import annotations

import copy
import json
import math
import re
import reprlib
import warnings
from dataclasses import replace

from vtlib import _schema as S
from vtlib import _validate
from vtlib._paths import data_path
from vtlib.elements import BEAM_TYPES
from vtlib.model import (
    DEFAULT_GRAVITY,
    DIRECTIONS,
    ELEMENT_TYPES,
    CamTappetGeometry,
    Connection,
    ConnectionSpring,
    Element,
    LumpedMass,
    Material,
    Node,
    Section,
    ValveSpring,
    ValveTrain,
)

SECTION_SHAPES = ("area", "tube", "circle", "rectangle")
SOURCE_PREFIXES = ("paper", "literature:", "reconstruction:")
# layout, not parameter values: an object holding only these needs no source
_STRUCTURAL_KEYS = ("signs [-]",)
_UNIT_KEY = re.compile(r".*\[[^\]]+\]$")
_ROLE_KEYS = (
    "cam contact node",
    "valve head node",
    "pivot node",
    "pushrod element",
    "valve element",
    "valve spring element",
    "lash connection",
    "pivot connection",
    "rocker part",
)
_TOP_LEVEL_KEYS = ("materials", "nodes", "sections", "elements", "connections", "roles",
                   "valve spring", "damping", "cam tappet")  # fmt: skip

# The keys each object of the file may hold, one line per key (docs/case-files.md): kind,
# unit (in the key) and plausible range in SI (outside it: a warning naming the likely unit
# slip). Every object may also hold "source" and "note". A new key is one line here, beside
# its reader below; the reader checks what is valid, the schema what exists and is plausible.
SCHEMA = {
    "valve train": {
        "format": S.choice("vtlib valvetrain 1"),
        "title": S.text(),
        "conventions": S.texts(),
        "node numbering": S.texts(),
        "materials": S.named("material"),
        "nodes": S.objects("node"),
        "sections": S.named("section"),
        "elements": S.objects("element"),
        "lumped masses": S.objects("lumped mass"),
        "connections": S.objects("connection"),
        "roles": S.obj("roles"),
        "valve spring": S.obj("valve spring"),
        "environment": S.obj("environment"),
        "damping": S.obj("damping"),
        "cam tappet": S.obj("cam tappet"),
    },
    "material": {
        "E [Pa]": S.number(1e9, 1e12),
        "nu [-]": S.number(0.05, 0.5),
        "rho [kg/m^3]": S.number(500.0, 25e3),
        "yield strength [Pa]": S.number(5e7, 3e9),
    },
    "section": S.Variants(
        key="shape",
        common={"shear coefficient [-]": S.number(0.5, 1.0)},
        cases={
            "area": {"A [m^2]": S.number(1e-7, 1e-2), "I [m^4]": S.number(1e-14, 1e-6)},
            "circle": {"diameter [m]": S.number(1e-3, 0.1)},
            "tube": {
                "outer diameter [m]": S.number(2e-3, 0.1),
                "wall thickness [m]": S.number(2e-4, 0.02),
            },
            "rectangle": {"width [m]": S.number(1e-3, 0.1), "height [m]": S.number(1e-3, 0.1)},
        },
    ),
    "node": {
        "id": S.text(),
        "name": S.text(),
        "x [m]": S.number(-1.0, 1.0),
        "z [m]": S.number(-1.0, 1.0),
        "dofs": S.texts(),
    },
    "element": S.Variants(
        key="type",
        common={"id": S.text(), "part": S.text(), "name": S.text(), "nodes": S.texts()},
        cases={
            "bar": {"axis": S.choice("x", "z"), "section": S.text(), "material": S.text()},
            "plane_bar": {"section": S.text(), "material": S.text()},
            "frame": {"beam": S.choice(*BEAM_TYPES), "section": S.text(), "material": S.text()},
            "spring_bar": {
                "axis": S.choice("x", "z"),
                "stiffness [N/m]": S.number(1e3, 1e6),
                "mass [kg]": S.number(1e-3, 0.5),
            },
        },
    ),
    "lumped mass": {
        "name": S.text(),
        "part": S.text(),
        "node": S.text(),
        "mass [kg]": S.number(1e-4, 1.0),
        "part total mass [kg]": S.number(1e-3, 2.0),
    },
    "connection": S.Variants(
        key="unilateral",
        key_field=S.flag(),
        default=False,
        common={
            "id": S.text(),
            "name": S.text(),
            "nodes": S.texts(),
            "directions": S.keyed("connection spring", DIRECTIONS),
        },
        cases={False: {}, True: {"closed in full contact": S.flag(), "signs [-]": S.integers()}},
    ),
    "connection spring": {
        "stiffness [N/m]": S.number(1e5, 1e11),
        "damping [N s/m]": S.number(0.0, 1e5, null=True),
        "gap [m]": S.number(0.0, 2e-3),
    },
    "roles": {key: S.text() for key in _ROLE_KEYS},
    "valve spring": {
        "element": S.text(),
        "preload [N]": S.number(20.0, 3000.0),
        "element count [-]": S.number(1.0, 64.0),
        "solid length [m]": S.number(5e-3, 0.1),
    },
    "environment": {"gravity [m/s^2]": S.number(0.0, 20.0)},
    "damping": {"ratio [-]": S.number(0.0, 0.3), "modes [1-based]": S.integers()},
    "cam tappet": {
        "geometry": S.obj("cam tappet geometry"),
        "cam material": S.text(),
        "tappet material": S.text(),
        "surfaces": S.obj("cam tappet surfaces"),
        "tappet bore": S.obj("tappet bore"),
        "reference dry contact stiffness": S.obj("reference stiffness"),
        "reference oil film stiffness": S.obj("reference stiffness"),
    },
    "cam tappet geometry": {
        "base radius [m]": S.number(5e-3, 0.1),
        "cam width [m]": S.number(2e-3, 0.06),
        "tappet face radius [m]": S.number(3e-3, 0.06),
        "tappet thickness [m]": S.number(1e-3, 0.03),
    },
    "cam tappet surfaces": {
        "composite roughness [m]": S.number(1e-9, 5e-6),
        "asperity density [1/m^2]": S.number(1e7, 1e13),
        "asperity tip radius [m]": S.number(1e-6, 5e-3),
        "Greenwood-Tripp group [-]": S.number(1e-7, 1e-1),
        "boundary friction coefficient [-]": S.number(0.01, 0.3),
    },
    "tappet bore": {
        "guided length [m]": S.number(5e-3, 0.1),
        "friction coefficient [-]": S.number(0.005, 0.3),
    },
    "reference stiffness": {"stiffness [N/m]": S.number(1e6, 1e12)},
}


def load_valvetrain(path=None) -> ValveTrain:
    """Load and validate a valve-train data file.

    Parameters
    ----------
    path : str or Path, optional
        A ``valvetrain.json`` file, or a folder holding one. Default: the packaged
        ``data/valvetrain.json`` (docs/model.md's 7 elements, 11 nodes, 20 DOFs).

    Returns
    -------
    ValveTrain

    Raises
    ------
    ValueError
        naming the file, the entry, the value and what is valid: unknown node, section or
        material; negative or zero stiffness, mass or size; a number whose key has no unit;
        a missing ``source``; a part not connected to the rest of the train.
    """
    path = data_path("valvetrain.json") if path is None else _validate.path("path", path)
    if path.is_dir():
        path = path / "valvetrain.json"
    if not path.is_file():
        raise ValueError(f"valve-train data file must be an existing file, got {str(path)!r}")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError as err:
        raise ValueError(
            f"{path}: not a UTF-8 text file ({err.reason} at byte {err.start})"
        ) from None
    except json.JSONDecodeError as err:
        raise ValueError(f"{path}: not valid JSON ({err})") from None
    return train_from_dict(data, origin=str(path))


def train_from_dict(data: dict, origin: str = "<dict>") -> ValveTrain:
    """Build a checked ValveTrain from a dict with the layout of ``data/valvetrain.json``.

    The dict is copied, never modified. Raises ValueError as ``load_valvetrain`` does.
    """
    data = copy.deepcopy(_object(data, origin, "valve train"))
    implausible = S.check(data, SCHEMA, "valve train", origin)
    _check_units_and_sources(data, origin, "")
    for key in _TOP_LEVEL_KEYS:
        if key not in data:
            raise ValueError(f"{origin}: missing top-level entry {key!r}")

    materials = {
        name: _material(name, m, f"{origin}: materials[{name!r}]")
        for name, m in _child(data, "materials", origin, "materials").items()
    }
    sections = {
        name: _section(name, s, f"{origin}: sections[{name!r}]")
        for name, s in _child(data, "sections", origin, "sections").items()
    }
    nodes = _nodes(_list(data, "nodes", origin), origin)
    node_map = {n.id: n for n in nodes}
    elements = _elements(_list(data, "elements", origin), node_map, materials, sections, origin)
    connections = _connections(_list(data, "connections", origin), node_map, origin)
    lumped = _lumped(data.get("lumped masses", []), node_map, elements, origin)
    roles = _roles(_child(data, "roles", origin, "roles"), node_map, elements, connections, origin)
    preload, count, solid = _valve_spring(
        _child(data, "valve spring", origin, "valve spring"), roles, origin
    )
    spring = next(e for e in elements if e.id == roles["valve spring element"])
    nodes, elements, chain = _spring_chain(nodes, elements, spring, count, origin)
    n_dof = sum(len(n.dofs) for n in nodes)
    ratio, modes = _damping(_child(data, "damping", origin, "damping"), n_dof, origin)
    gravity = DEFAULT_GRAVITY
    if "environment" in data:
        gravity = _gravity(_child(data, "environment", origin, "environment"), origin)
    cam_tappet = _cam_tappet(_child(data, "cam tappet", origin, "cam tappet"), materials, origin)
    _check_connected(nodes, elements, connections, roles, origin)
    S.warn(implausible)
    return ValveTrain(
        nodes=nodes,
        elements=elements,
        connections=connections,
        lumped_masses=lumped,
        cam_tappet=cam_tappet,
        spring_preload=preload,
        damping_ratio=ratio,
        damping_modes=modes,
        roles=roles,
        origin=origin,
        _data=data,
        gravity=gravity,
        spring=ValveSpring(
            rate=spring.stiffness,
            mass=spring.mass,
            elements=chain,
            installed_length=spring.length,
            solid_length=solid,
        ),
    )


# ---------------------------------------------------------------- what every entry obeys


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _check_units_and_sources(obj, origin, path):
    """Every number sits under a key with a unit; every object holding numbers has a source."""
    if isinstance(obj, list):
        for i, item in enumerate(obj):
            _check_units_and_sources(item, origin, f"{path}[{i}]")
        return
    if not isinstance(obj, dict):
        return
    holds_numbers = False
    for key, v in obj.items():
        numeric = _is_number(v) or (
            isinstance(v, list) and len(v) > 0 and all(_is_number(x) for x in v)
        )
        if numeric or v is None and key not in ("source",):
            if not _UNIT_KEY.match(key):
                raise ValueError(
                    f"{origin}: {path or 'top level'}: the number under {key!r} has no unit; "
                    f"write the key with its unit in brackets, e.g. '{key} [m]' or '{key} [-]'"
                )
            # contact signs are layout (which way a contact closes), not parameter values
            holds_numbers = holds_numbers or (numeric and key not in _STRUCTURAL_KEYS)
        elif isinstance(v, (dict, list)):
            _check_units_and_sources(v, origin, f"{path}.{key}" if path else key)
    if holds_numbers:
        src = obj.get("source")
        if not isinstance(src, str) or not src.startswith(SOURCE_PREFIXES):
            raise ValueError(
                f"{origin}: {path or 'top level'}: every object holding numbers needs a 'source' "
                f"starting with one of {list(SOURCE_PREFIXES)}, got {src!r}"
            )


def _object(value, where, kind):
    """``value`` if it is a JSON object; ``kind`` names what it is ("material", "node", ...).

    Every object the readers below take passes through here, so what holds for every object
    of a kind is checked in this one place.
    """
    if not isinstance(value, dict):
        raise ValueError(f"{where} must be a JSON object ({kind}), got {reprlib.repr(value)}")
    return value


def _child(obj, key, where, kind):
    """The object under ``key`` of ``obj`` (see :func:`_object`)."""
    return _object(obj.get(key), f"{where}: {key!r}", kind)


def _list(obj, key, where):
    v = obj.get(key)
    if not isinstance(v, list):
        raise ValueError(f"{where}: {key!r} must be a JSON list, got {v!r}")
    return v


def _req(obj, key, where):
    if key not in obj:
        raise ValueError(f"{where}: missing {key!r}")
    return obj[key]


def _positive_entry(obj, key, where):
    """The number under ``key`` (its unit in brackets), finite and > 0."""
    unit = key[key.rindex("[") + 1 : -1]
    return _validate.positive(f"{where} {key!r}", _req(obj, key, where), unit)


def _records(raw, origin, key, kind):
    """(where, record) for each object of a list in the train file, ids checked unique.

    ``where`` names the record for error messages, e.g. "file: elements[2] ('pushrod')".
    """
    seen = set()
    for i, item in enumerate(raw):
        where = f"{origin}: {key}[{i}]"
        _object(item, where, kind)
        if not isinstance(item.get("id"), str):
            raise ValueError(f"{where} must have a string 'id', got {item!r}")
        where = f"{origin}: {key}[{i}] ({item['id']!r})"
        if item["id"] in seen:
            raise ValueError(f"{where}: {kind} id appears twice")
        seen.add(item["id"])
        yield where, item


# ---------------------------------------------------------------- one reader per kind of entry


def _material(name, m, where):
    _object(m, where, "material")
    return Material(
        name=name,
        E=_validate.positive(f"{where} 'E [Pa]'", _req(m, "E [Pa]", where), "Pa"),
        nu=_validate.in_range(f"{where} 'nu [-]'", _req(m, "nu [-]", where), -1.0, 0.5, "-"),
        rho=_validate.positive(f"{where} 'rho [kg/m^3]'", _req(m, "rho [kg/m^3]", where), "kg/m^3"),
        yield_strength=(
            _validate.positive(f"{where} 'yield strength [Pa]'", m["yield strength [Pa]"], "Pa")
            if "yield strength [Pa]" in m
            else None
        ),
    )


def _section(name, s, where):
    _object(s, where, "section")
    shape = _validate.choice(f"{where} 'shape'", s.get("shape"), SECTION_SHAPES)

    def pos(key):
        return _positive_entry(s, key, where)

    I = D = None
    if shape == "area":
        A = pos("A [m^2]")
        if "I [m^4]" in s:
            I = pos("I [m^4]")
    elif shape == "circle":
        D = pos("diameter [m]")
        A, I = math.pi * D**2 / 4.0, math.pi * D**4 / 64.0
    elif shape == "tube":
        D, t = pos("outer diameter [m]"), pos("wall thickness [m]")
        if 2.0 * t >= D:
            raise ValueError(
                f"{where} 'wall thickness [m]' must be < half the outer diameter ({D / 2!r} m), "
                f"got {t!r} m"
            )
        d = D - 2.0 * t
        A, I = math.pi * (D**2 - d**2) / 4.0, math.pi * (D**4 - d**4) / 64.0
    else:
        b, h = pos("width [m]"), pos("height [m]")
        A, I = b * h, b * h**3 / 12.0
    kappa = None
    if "shear coefficient [-]" in s:
        kappa = _validate.in_range(
            f"{where} 'shear coefficient [-]'", s["shear coefficient [-]"], 1e-3, 1.0, "-"
        )
    return Section(name=name, shape=shape, A=A, I=I, shear_coefficient=kappa, outer_diameter=D)


def _nodes(raw, origin):
    nodes = []
    for where, n in _records(raw, origin, "nodes", "node"):
        dofs = n.get("dofs")
        if (
            not isinstance(dofs, list)
            or any(d not in DIRECTIONS for d in dofs)
            or len(set(dofs)) != len(dofs)
        ):
            raise ValueError(
                f"{where} 'dofs' must be a list of distinct entries of {list(DIRECTIONS)}, "
                f"got {dofs!r}"
            )
        nodes.append(
            Node(
                id=n["id"],
                name=str(n.get("name", n["id"])),
                x=_validate.finite(f"{where} 'x [m]'", _req(n, "x [m]", where), "m"),
                z=_validate.finite(f"{where} 'z [m]'", _req(n, "z [m]", where), "m"),
                dofs=tuple(dofs),
            )
        )
    if not nodes:
        raise ValueError(f"{origin}: 'nodes' must list at least one node")
    return tuple(nodes)


def _node_ref(node_map, nid, where):
    if nid not in node_map:
        raise ValueError(
            f"{where} names node {nid!r}, which is not among the nodes {list(node_map)}"
        )
    return node_map[nid]


def _needs(node, direction, where):
    if not node.fixed and direction not in node.dofs:
        raise ValueError(
            f"{where} acts in {direction!r} at node {node.id!r}, whose DOFs are {list(node.dofs)}"
        )


def _elements(raw, node_map, materials, sections, origin):
    out = []
    for where, e in _records(raw, origin, "elements", "element"):
        etype = _validate.choice(f"{where} 'type'", e.get("type"), ELEMENT_TYPES)
        ids = e.get("nodes")
        if not isinstance(ids, list) or len(ids) != 2 or ids[0] == ids[1]:
            raise ValueError(f"{where} 'nodes' must be two different node ids, got {ids!r}")
        a, b = (_node_ref(node_map, nid, where) for nid in ids)
        dx, dz = b.x - a.x, b.z - a.z
        length = math.hypot(dx, dz)
        if length <= 0.0:
            raise ValueError(f"{where}: nodes {ids} coincide; an element needs a length > 0 [m]")
        angle = math.atan2(dz, dx)
        kw = dict(id=e["id"], part=str(e.get("part", e["id"])), type=etype, nodes=tuple(ids),
                  length=length, angle=angle)  # fmt: skip
        if etype in ("bar", "spring_bar"):
            axis = _validate.choice(f"{where} 'axis'", e.get("axis"), ("x", "z"))
            across = dz if axis == "x" else dx
            if abs(across) > 1e-9 * length:
                raise ValueError(
                    f"{where}: a bar along {axis!r} needs its nodes on a line parallel to "
                    f"{axis.upper()}; they are {across!r} m apart across it"
                )
            for n in (a, b):
                _needs(n, axis, where)
            kw["axis"] = axis
        elif etype == "plane_bar":
            for n in (a, b):
                for d in ("x", "z"):
                    _needs(n, d, where)
        else:
            for n in (a, b):
                for d in DIRECTIONS:
                    _needs(n, d, where)
            kw["beam"] = _validate.choice(f"{where} 'beam'", e.get("beam"), BEAM_TYPES)
        if etype == "spring_bar":
            kw["stiffness"] = _positive_entry(e, "stiffness [N/m]", where)
            kw["mass"] = _positive_entry(e, "mass [kg]", where)
        else:
            mat, sec = e.get("material"), e.get("section")
            if mat not in materials:
                raise ValueError(
                    f"{where} 'material' must be one of {list(materials)}, got {mat!r}"
                )
            if sec not in sections:
                raise ValueError(f"{where} 'section' must be one of {list(sections)}, got {sec!r}")
            kw["material"], kw["section"] = materials[mat], sections[sec]
            if etype == "frame" and sections[sec].I is None:
                raise ValueError(f"{where}: a frame needs a section with a second moment 'I [m^4]'")
            if kw.get("beam") == "timoshenko" and sections[sec].shear_coefficient is None:
                raise ValueError(
                    f"{where}: a Timoshenko beam needs 'shear coefficient [-]' in section {sec!r}"
                )
        out.append(Element(**kw))
    if not out:
        raise ValueError(f"{origin}: 'elements' must list at least one element")
    return tuple(out)


def _connections(raw, node_map, origin):
    out = []
    for where, c in _records(raw, origin, "connections", "connection"):
        ids = c.get("nodes")
        if not isinstance(ids, list) or len(ids) not in (1, 2) or len(set(ids)) != len(ids):
            raise ValueError(
                f"{where} 'nodes' must be one node id (to ground) or two different ones,"
                f" got {ids!r}"
            )
        nodes = [_node_ref(node_map, nid, where) for nid in ids]
        dirs = c.get("directions")
        if not isinstance(dirs, dict) or not dirs:
            raise ValueError(
                f"{where} 'directions' must map 'x'/'z'/'theta' to springs, got {dirs!r}"
            )
        unilateral = bool(c.get("unilateral", False))
        springs = []
        for d, s in dirs.items():
            w = f"{where} directions[{d!r}]"
            _validate.choice(f"{where} direction", d, DIRECTIONS)
            _object(s, w, "connection spring")
            for n in nodes:
                _needs(n, d, w)
            k = _positive_entry(s, "stiffness [N/m]", w)
            damping = s.get("damping [N s/m]")
            if damping is not None:
                damping = _validate.non_negative(f"{w} 'damping [N s/m]'", damping, "N s/m")
            gap = 0.0
            if unilateral and "gap [m]" in s:
                gap = _validate.non_negative(f"{w} 'gap [m]'", s["gap [m]"], "m")
            elif "gap [m]" in s:
                raise ValueError(f"{w}: only a unilateral connection has a 'gap [m]'")
            springs.append(ConnectionSpring(d, k, damping, gap))
        signs = ()
        closed = True
        normal = None
        if unilateral:
            # the direction with a gap is the contact's normal (it only pushes); any other
            # direction is a lateral spring that holds only while the normal one is closed
            normals = [d for d, s in dirs.items() if isinstance(s, dict) and "gap [m]" in s]
            if len(normals) != 1:
                raise ValueError(
                    f"{where}: a unilateral connection needs exactly one direction with a "
                    f"'gap [m]' (its normal; the others act while it is closed), got {normals}"
                )
            normal = normals[0]
            springs.sort(key=lambda sp: sp.direction != normal)
            signs = c.get("signs [-]")
            if (
                not isinstance(signs, list)
                or len(signs) != len(ids)
                or any(s not in (1, -1) for s in signs)
            ):
                raise ValueError(
                    f"{where} 'signs [-]' must give +1 or -1 for each of its {len(ids)} node(s), "
                    f"got {signs!r}"
                )
            if len(signs) == 2 and signs[0] == signs[1]:
                raise ValueError(
                    f"{where} 'signs [-]' of a two-node contact must differ, got {signs}"
                )
            closed = c.get("closed in full contact")
            if not isinstance(closed, bool):
                raise ValueError(
                    f"{where} 'closed in full contact' must be true or false, got {closed!r}"
                )
            signs = tuple(signs)
        out.append(
            Connection(
                id=c["id"],
                name=str(c.get("name", c["id"])),
                nodes=tuple(ids),
                springs=tuple(springs),
                unilateral=unilateral,
                closed_in_full_contact=closed,
                signs=signs,
                normal=normal,
            )
        )
    return tuple(out)


def _lumped(raw, node_map, elements, origin):
    if not isinstance(raw, list):
        raise ValueError(f"{origin}: 'lumped masses' must be a JSON list, got {raw!r}")
    out = []
    for i, m in enumerate(raw):
        where = f"{origin}: lumped masses[{i}]"
        _object(m, where, "lumped mass")
        node = _node_ref(node_map, m.get("node"), where)
        if node.fixed:
            raise ValueError(f"{where}: node {node.id!r} is fixed; a mass there does nothing")
        part = str(m.get("part", m.get("name", node.id)))
        if "mass [kg]" in m:
            mass = _validate.positive(f"{where} 'mass [kg]'", m["mass [kg]"], "kg")
        elif "part total mass [kg]" in m:
            total = _validate.positive(
                f"{where} 'part total mass [kg]'", m["part total mass [kg]"], "kg"
            )
            in_elements = sum(e.element_mass for e in elements if e.part == part)
            mass = total - in_elements
            if mass <= 0.0:
                raise ValueError(
                    f"{where} 'part total mass [kg]' must exceed the mass of part {part!r}'s "
                    f"elements ({in_elements!r} kg), got {total!r} kg"
                )
        else:
            raise ValueError(f"{where}: needs 'mass [kg]' or 'part total mass [kg]'")
        out.append(LumpedMass(name=str(m.get("name", part)), part=part, node=node.id, mass=mass))
    return tuple(out)


def _roles(raw, node_map, elements, connections, origin):
    where = f"{origin}: roles"
    roles = {}
    eids = {e.id: e for e in elements}
    cids = {c.id: c for c in connections}
    for key in _ROLE_KEYS:
        v = _req(raw, key, where)
        if key.endswith("node"):
            _node_ref(node_map, v, f"{where} {key!r}")
            if "z" not in node_map[v].dofs:
                raise ValueError(f"{where} {key!r}: node {v!r} needs a 'z' DOF")
        elif key.endswith("element") and v not in eids:
            raise ValueError(f"{where} {key!r} must be one of {list(eids)}, got {v!r}")
        elif key.endswith("connection") and v not in cids:
            raise ValueError(f"{where} {key!r} must be one of {list(cids)}, got {v!r}")
        elif key == "rocker part" and not any(e.part == v for e in elements):
            raise ValueError(f"{where} 'rocker part' must name a part of the elements, got {v!r}")
        roles[key] = v
    if eids[roles["valve spring element"]].type != "spring_bar":
        raise ValueError(f"{where} 'valve spring element' must be a 'spring_bar' element")
    if eids[roles["pushrod element"]].type not in ("plane_bar", "frame"):
        raise ValueError(f"{where} 'pushrod element' must be a 'plane_bar' or 'frame' element")
    lash = cids[roles["lash connection"]]
    if not lash.unilateral:
        raise ValueError(f"{where} 'lash connection' {lash.id!r} must be unilateral (it has a gap)")
    return roles


def _valve_spring(raw, roles, origin):
    """(preload [N], element count N, solid length [m] or None) of the valve spring (the
    spring element itself, its rate and mass, is in the elements)."""
    where = f"{origin}: valve spring"
    if raw.get("element") != roles["valve spring element"]:
        raise ValueError(
            f"{where}: 'element' must be the valve spring element "
            f"{roles['valve spring element']!r}, got {raw.get('element')!r}"
        )
    preload = _validate.non_negative(f"{where} 'preload [N]'", _req(raw, "preload [N]", where), "N")
    count = raw.get("element count [-]", 1)
    if not (_is_number(count) and count == int(count) and count >= 1):
        raise ValueError(
            f"{where} 'element count [-]' must be a whole number >= 1 (1: the spring as one "
            f"element, the paper's layout), got {count!r}"
        )
    solid = None
    if "solid length [m]" in raw:
        solid = _validate.positive(f"{where} 'solid length [m]'", raw["solid length [m]"], "m")
    return preload, int(count), solid


def _spring_chain(nodes, elements, spring, count, origin):
    """The valve spring as ``count`` spring_bar elements in one chain from its retainer to
    its seat: (nodes, elements, chain ids from the retainer), ``count - 1`` evenly spaced
    coil nodes added. Each element has ``count`` times the spring's rate and a ``count``-th
    of its mass, so the chain has the spring's rate and mass (docs/model.md section 1)."""
    where = f"{origin}: elements ({spring.id!r}, the valve spring)"
    node_map = {n.id: n for n in nodes}
    a, b = (node_map[i] for i in spring.nodes)
    if a.fixed == b.fixed:
        raise ValueError(
            f"{where} must run from the retainer (a node with DOFs) to its seat (a fixed node), "
            f"got nodes {list(spring.nodes)} ({'both fixed' if a.fixed else 'neither fixed'})"
        )
    others = [e.id for e in elements if e.part == spring.part and e.id != spring.id]
    if others:
        raise ValueError(
            f"{where}: the valve spring is one chain from its retainer to its seat, made of "
            f"element {spring.id!r} and the valve spring's 'element count [-]'; part "
            f"{spring.part!r} also holds elements {others}"
        )
    retainer, seat = (a, b) if b.fixed else (b, a)
    if count == 1:
        return nodes, elements, (spring.id,)
    coil = [
        Node(
            id=f"{spring.id}.n{i}",
            name=f"valve spring, coil node {i} of {count - 1}",
            x=retainer.x + (seat.x - retainer.x) * i / count,
            z=retainer.z + (seat.z - retainer.z) * i / count,
            dofs=(spring.axis,),
        )
        for i in range(1, count)
    ]
    ends = [retainer.id, *(n.id for n in coil), seat.id]
    parts = tuple(
        replace(
            spring,
            id=f"{spring.id}.{i + 1}",
            nodes=(ends[i], ends[i + 1]),
            length=spring.length / count,
            stiffness=spring.stiffness * count,
            mass=spring.mass / count,
        )
        for i in range(count)
    )
    k = elements.index(spring)
    at = nodes.index(retainer) + 1
    return (
        nodes[:at] + tuple(coil) + nodes[at:],
        elements[:k] + parts + elements[k + 1 :],
        tuple(e.id for e in parts),
    )


def _damping(raw, n_dof, origin):
    """(ratio [-], (mode, mode)) of the Rayleigh damping target."""
    where = f"{origin}: damping"
    ratio = _validate.in_range(f"{where} 'ratio [-]'", _req(raw, "ratio [-]", where), 0.0, 1.0, "-")
    modes = _req(raw, "modes [1-based]", where)
    if (
        not isinstance(modes, list)
        or len(modes) != 2
        or not all(isinstance(m, int) and 1 <= m <= n_dof for m in modes)
        or modes[0] == modes[1]
    ):
        raise ValueError(
            f"{where} 'modes [1-based]' must be two different mode numbers in 1..{n_dof}, "
            f"got {modes!r}"
        )
    return ratio, (modes[0], modes[1])


def _gravity(raw, origin):
    """Gravity [m/s^2] of the environment (DEFAULT_GRAVITY where it gives none)."""
    if "gravity [m/s^2]" not in raw:
        return DEFAULT_GRAVITY
    return _validate.non_negative(
        f"{origin}: environment 'gravity [m/s^2]'", raw["gravity [m/s^2]"], "m/s^2"
    )


def _cam_tappet(raw, materials, origin):
    where = f"{origin}: cam tappet"

    def mat(key):
        name = raw.get(key)
        if name not in materials:
            raise ValueError(f"{where} {key!r} must be one of {list(materials)}, got {name!r}")
        return materials[name]

    geo = _child(raw, "geometry", where, "cam tappet geometry")
    # the surfaces are optional: without roughness data the smooth-film law is used (warned)
    surf = _child(raw, "surfaces", where, "cam tappet surfaces") if "surfaces" in raw else {}
    sw = f"{where} surfaces"
    sigma_key = "composite roughness [m]"
    bore = _tappet_bore(raw, where)
    dry = _child(raw, "reference dry contact stiffness", where, "reference stiffness")
    oil = _child(raw, "reference oil film stiffness", where, "reference stiffness")
    gw = f"{where} geometry"
    return CamTappetGeometry(
        base_radius=_positive_entry(geo, "base radius [m]", gw),
        cam_width=_positive_entry(geo, "cam width [m]", gw),
        tappet_face_radius=_positive_entry(geo, "tappet face radius [m]", gw),
        tappet_thickness=_positive_entry(geo, "tappet thickness [m]", gw),
        cam_material=mat("cam material"),
        tappet_material=mat("tappet material"),
        roughness=_roughness(surf, sw),
        composite_roughness=_positive_entry(surf, sigma_key, sw) if sigma_key in surf else None,
        tappet_bore=bore,
        reference_dry_stiffness=_positive_entry(
            dry, "stiffness [N/m]", f"{where} reference dry contact stiffness"
        ),
        reference_oil_stiffness=_positive_entry(
            oil, "stiffness [N/m]", f"{where} reference oil film stiffness"
        ),
    )


def _coefficient_entry(obj, key, where):
    """A friction coefficient under ``key`` [-]: finite, > 0 and < 1 (a switch turns the
    friction off, not a zero coefficient)."""
    value = _validate.real(f"{where} {key!r}", _req(obj, key, where), "-", "a number")
    if not (math.isfinite(value) and 0.0 < value < 1.0):
        raise ValueError(f"{where} {key!r} must be finite with 0 < value < 1 [-], got {value!r}")
    return value


def _roughness(surf, where):
    """The asperity data for the mixed-lubrication law (vtlib.ehl.mixed.Roughness), or None
    with a warning that the smooth-film law is used.

    Either ``asperity density [1/m^2]`` and ``asperity tip radius [m]``, or the
    ``Greenwood-Tripp group [-]`` K', beside the composite roughness and the
    ``boundary friction coefficient [-]``.
    """
    from vtlib.ehl.mixed import Roughness

    asperity_keys = ("asperity density [1/m^2]", "asperity tip radius [m]")
    group_key = "Greenwood-Tripp group [-]"
    given = [k for k in (*asperity_keys, group_key) if k in surf]
    if not given:
        no_sigma = (
            ""
            if "composite roughness [m]" in surf
            else "; without 'composite roughness [m]' the film parameter lambda is not computed"
        )
        warnings.warn(
            f"{where}: no asperity data ({' and '.join(asperity_keys)}, or {group_key!r}): "
            "the smooth-film law is used (no load sharing with the asperities, no boundary "
            f"friction){no_sigma}; the simulation's frame says so in its film flag",
            UserWarning,
            stacklevel=4,
        )
        return None
    if group_key in given and len(given) > 1:
        raise ValueError(
            f"{where}: give either {' and '.join(repr(k) for k in asperity_keys)} or "
            f"{group_key!r}, not both; got {given}"
        )
    sigma = _positive_entry(surf, "composite roughness [m]", where)
    mu = _coefficient_entry(surf, "boundary friction coefficient [-]", where)
    source = surf.get("source", "")
    if group_key in given:
        return Roughness(sigma, _positive_entry(surf, group_key, where), mu, source=source)
    density = _positive_entry(surf, asperity_keys[0], where)
    radius = _positive_entry(surf, asperity_keys[1], where)
    return Roughness.from_asperities(sigma, density, radius, mu, source=source)


def _tappet_bore(raw, where):
    """The tappet's bore (vtlib.dynamics.friction.TappetBore), or None where not given."""
    if "tappet bore" not in raw:
        return None
    from vtlib.dynamics.friction import TappetBore

    bw = f"{where} tappet bore"
    bore = _child(raw, "tappet bore", where, "tappet bore")
    return TappetBore(
        guided_length=_positive_entry(bore, "guided length [m]", bw),
        friction_coefficient=_coefficient_entry(bore, "friction coefficient [-]", bw),
        source=bore.get("source", ""),
    )


def _check_connected(nodes, elements, connections, roles, origin):
    """Every node must be tied, through elements and connections, to ground or the cam."""
    parent = {n.id: n.id for n in nodes}
    parent["ground"] = "ground"

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    def union(a, b):
        parent[find(a)] = find(b)

    for n in nodes:
        if n.fixed:
            union(n.id, "ground")
    for e in elements:
        union(*e.nodes)
    for c in connections:
        union(c.nodes[0], c.nodes[1] if len(c.nodes) > 1 else "ground")
    union(roles["cam contact node"], "ground")
    loose = [n.id for n in nodes if find(n.id) != find("ground")]
    if loose:
        raise ValueError(
            f"{origin}: disconnected part: nodes {loose} are tied to neither ground nor the cam "
            "through any element or connection"
        )
