"""Robot model files: the ``example-robot-data`` URDFs and a cache of engine-ready copies.

MuJoCo cannot load these URDFs as shipped: it keeps ``package://`` paths literally, cannot decode
COLLADA (``.dae``) meshes and rejects TIAGo links whose inertia tensors are not physical. This
module writes a *prepared* URDF per robot into a cache folder — mesh paths made absolute, ``.dae``
meshes converted to STL, inertias sanitized, locked joints turned into fixed joints — so nothing
machine-specific is ever committed. The cache lives under ``$CLOTHLAB_CACHE`` (default
``~/.cache/clothlab``) in ``robots/``; entries are keyed by a hash of the source URDF text, the
folder it is installed in (a prepared URDF names its meshes by absolute path, so a copy made for
another virtual environment points into that one), the converter version and this code, and
are regenerated whenever they are missing.
"""

from __future__ import annotations

import functools
import hashlib
import os
import sysconfig
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from clothlab.errors import ClothlabError
from clothlab.robots.spec import RobotSpec

#: Bump when the preparation changes in a way the code fingerprint would not catch.
CONVERTER_VERSION = "1"
#: Prefix of mesh paths in the ``example-robot-data`` URDFs.
PACKAGE_PREFIX = "package://example-robot-data/robots/"
#: URDFs with primitive (sphere, cylinder, box) collision proxies, by the URDF they stand in for.
PRIMITIVE_COLLISION_URDF = {
    "panda_description/urdf/panda.urdf": "panda_description/urdf/panda_collision.urdf",
}
#: A box link that encloses a whole hand, by URDF: with primitive collisions it replaces the
#: collision geometry of its parent link's subtree (TIAGo's Hey5 palm and 19 finger links).
PRIMITIVE_HAND_BOX = {"tiago_description/robots/tiago.urdf": "hand_safety_box"}
#: Radius [m] of the solid sphere whose inertia replaces a non-physical inertia tensor.
SANITIZED_INERTIA_RADIUS_M = 0.01
#: Relative margin of the triangle inequality of sanitized principal moments of inertia [-].
INERTIA_BALANCE_MARGIN = 1e-4
_UPPER = ((0, 0, "ixx"), (1, 1, "iyy"), (2, 2, "izz"), (0, 1, "ixy"), (0, 2, "ixz"), (1, 2, "iyz"))
_ELEMENTS_DROPPED = ("gazebo", "transmission")
_JOINT_CHILDREN_DROPPED = ("limit", "mimic", "dynamics", "safety_controller", "calibration")


def robots_dir() -> Path:
    """The ``robots`` folder of the installed ``example-robot-data`` package.

    Raises:
        ClothlabError: The package is not installed.
    """
    roots = {Path(sysconfig.get_paths()[k]) for k in ("purelib", "platlib", "data")}
    for root in sorted(roots):
        for candidate in (root / "cmeel.prefix", root):
            path = candidate / "share" / "example-robot-data" / "robots"
            if path.is_dir():
                return path
    raise ClothlabError(
        "the example-robot-data robots folder was not found (looked for "
        "cmeel.prefix/share/example-robot-data/robots in site-packages); install it with "
        "`pip install example-robot-data`"
    )


def urdf_path(spec: RobotSpec) -> Path:
    """Absolute path of the source URDF of ``spec``.

    Raises:
        ClothlabError: The URDF file is missing.
    """
    path = robots_dir() / spec.urdf
    if not path.is_file():
        raise ClothlabError(f"{spec.name}: URDF {spec.urdf!r} not found under {robots_dir()}")
    return path


def cache_root() -> Path:
    """The clothlab cache folder for robot files: ``$CLOTHLAB_CACHE/robots``."""
    base = os.environ.get("CLOTHLAB_CACHE") or Path.home() / ".cache" / "clothlab"
    return Path(base).expanduser() / "robots"


@functools.cache
def code_fingerprint() -> str:
    """Hash of the converter version and the source of the modules that write cached files."""
    here = Path(__file__).parent
    files = [here / "assets.py", here / "mjcf.py"]
    text = CONVERTER_VERSION + "".join(f.read_text() for f in files if f.is_file())
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def model_dir(spec: RobotSpec, variant: str) -> Path:
    """Cache folder of one prepared robot model (created if missing).

    Args:
        spec: The robot.
        variant: What else changes the files, e.g. ``"primitive"`` or ``"mesh-visual"``.
    """
    # the install folder too: the prepared files name its meshes by absolute path, and a cache
    # shared by two virtual environments (a deleted clone's, a recreated one) must not hand one
    # the other's paths
    parts = [urdf_path(spec).read_text(), str(robots_dir()), repr(spec), variant]
    parts.append(code_fingerprint())
    proxy = PRIMITIVE_COLLISION_URDF.get(spec.urdf)
    if proxy:
        parts.append((robots_dir() / proxy).read_text())
    key = hashlib.sha256("\0".join(parts).encode()).hexdigest()[:16]
    path = cache_root() / f"{spec.name}-{variant}-{key}"
    path.mkdir(parents=True, exist_ok=True)
    return path


def write_atomic(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file and a rename."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    with os.fdopen(fd, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def mesh_as_stl(path: Path) -> Path:
    """An STL file with the mesh of ``path``: the file itself, or a cached conversion.

    ``.dae`` meshes are converted with trimesh (pycollada) into ``robots/meshes/<hash>.stl``,
    keyed by the source file's bytes and :data:`CONVERTER_VERSION`.
    """
    if path.suffix.lower() == ".stl":
        return path
    import trimesh

    data = path.read_bytes()
    key = hashlib.sha256(CONVERTER_VERSION.encode() + data).hexdigest()[:16]
    out = cache_root() / "meshes" / f"{path.stem}-{key}.stl"
    if not out.is_file():
        out.parent.mkdir(parents=True, exist_ok=True)
        mesh = trimesh.load(path, force="mesh")
        fd, tmp = tempfile.mkstemp(dir=out.parent, suffix=".stl")
        os.close(fd)
        mesh.export(tmp, file_type="stl")
        os.replace(tmp, out)
    return out


def prepared_urdf(spec: RobotSpec, collision: str, visual: bool) -> Path:
    """A URDF of ``spec`` that MuJoCo (and any other engine) loads as is, from the cache.

    Args:
        spec: The robot.
        collision: ``"primitive"`` (collision proxies where the package has them) or ``"mesh"``.
        visual: Keep the ``<visual>`` elements (their meshes are converted too).

    Returns:
        The path of the prepared URDF (written if missing).
    """
    variant = collision + ("-visual" if visual else "")
    out = model_dir(spec, variant) / f"{spec.name}.urdf"
    if out.is_file():
        return out
    root = ET.parse(urdf_path(spec)).getroot()
    if collision == "primitive" and spec.urdf in PRIMITIVE_COLLISION_URDF:
        _swap_collisions(root, spec)
    if collision == "primitive" and spec.urdf in PRIMITIVE_HAND_BOX:
        _box_hand(root, PRIMITIVE_HAND_BOX[spec.urdf])
    _lock_joints(root, spec)
    _drop_elements(root, visual)
    _sanitize_inertias(root)
    _resolve_meshes(root)
    ET.SubElement(ET.SubElement(root, "mujoco"), "compiler", fusestatic="false",
                  strippath="false", discardvisual=str(not visual).lower())  # fmt: skip
    write_atomic(out, ET.tostring(root, encoding="unicode"))
    return out


def movable_joints(root: ET.Element) -> list[str]:
    """Names of the non-fixed joints of a URDF tree."""
    return [j.get("name", "") for j in root.findall("joint") if j.get("type") != "fixed"]


def _lock_joints(root: ET.Element, spec: RobotSpec) -> None:
    """Turn every joint that is neither an arm joint nor a finger joint into a fixed joint."""
    keep = set(spec.arm_joints) | set(spec.gripper.finger_joints)
    missing = keep - set(movable_joints(root))
    if missing:
        raise ClothlabError(
            f"{spec.name}: joints {sorted(missing)} are not movable joints of {spec.urdf}; "
            f"it has: {', '.join(movable_joints(root))}"
        )
    for joint in root.findall("joint"):
        if joint.get("type") == "fixed" or joint.get("name") in keep:
            continue
        joint.set("type", "fixed")
        for child in [c for c in joint if c.tag in _JOINT_CHILDREN_DROPPED or c.tag == "axis"]:
            joint.remove(child)


def _swap_collisions(root: ET.Element, spec: RobotSpec) -> None:
    """Replace link collisions by the proxies of the primitive URDF, except on the fingers."""
    proxy = ET.parse(robots_dir() / PRIMITIVE_COLLISION_URDF[spec.urdf]).getroot()
    fingers = {
        j.find("child").get("link")  # type: ignore[union-attr]
        for j in root.findall("joint")
        if j.get("name") in spec.gripper.finger_joints
    }
    proxies = {link.get("name"): link.findall("collision") for link in proxy.findall("link")}
    for link in root.findall("link"):
        name = link.get("name")
        if name in fingers or name not in proxies:
            continue
        for old in link.findall("collision"):
            link.remove(old)
        for new in proxies[name]:
            link.append(new)


def _box_hand(root: ET.Element, box: str) -> None:
    """Drop the collisions of the links below ``box``'s parent link, except ``box``'s own."""
    children: dict[str, list[str]] = {}
    parent = ""
    for joint in root.findall("joint"):
        p, c = joint.find("parent"), joint.find("child")
        if p is not None and c is not None:
            children.setdefault(p.get("link", ""), []).append(c.get("link", ""))
            parent = p.get("link", "") if c.get("link") == box else parent
    below, stack = set(), list(children.get(parent, []))
    while stack:
        below.add(link := stack.pop())
        stack.extend(children.get(link, []))
    for link in root.findall("link"):
        if link.get("name") in below - {box}:
            for element in link.findall("collision"):
                link.remove(element)


def _drop_elements(root: ET.Element, visual: bool) -> None:
    """Drop simulator plugins, transmissions and (unless wanted) visual elements."""
    for tag in _ELEMENTS_DROPPED:
        for element in root.findall(tag):
            root.remove(element)
    if not visual:
        for link in root.findall("link"):
            for element in link.findall("visual"):
                link.remove(element)


def _sanitize_inertias(root: ET.Element) -> None:
    """Make the inertia tensors of massive links physical, with a margin for rounding.

    A tensor with a non-positive principal moment becomes that of a solid sphere of radius
    :data:`SANITIZED_INERTIA_RADIUS_M`; one that (nearly) violates the triangle inequality gets
    its smallest principal moment raised until ``A + B >= (1 + margin) C``, so that the 6-digit
    numbers MuJoCo writes to MJCF still compile.
    """
    keys = (("ixx", "ixy", "ixz"), ("ixy", "iyy", "iyz"), ("ixz", "iyz", "izz"))
    for inertial in root.iter("inertial"):
        mass_el, tensor = inertial.find("mass"), inertial.find("inertia")
        mass = float(mass_el.get("value", "0")) if mass_el is not None else 0.0
        if tensor is None or mass <= 0:
            continue
        inertia = np.array([[float(tensor.get(k, "0")) for k in row] for row in keys])
        eig, vec = np.linalg.eigh(inertia)
        if eig[0] <= 0:
            inertia = np.eye(3) * 0.4 * mass * SANITIZED_INERTIA_RADIUS_M**2
        elif eig[0] + eig[1] < (1 + INERTIA_BALANCE_MARGIN) * eig[2]:
            eig[0] = (1 + INERTIA_BALANCE_MARGIN) * eig[2] - eig[1]
            inertia = vec @ np.diag(eig) @ vec.T
        else:
            continue
        tensor.attrib.update({k: repr(float(inertia[i, j])) for i, j, k in _UPPER})


def _resolve_meshes(root: ET.Element) -> None:
    """Make mesh paths absolute and point ``.dae`` meshes to cached STL conversions."""
    base = robots_dir()
    for mesh in root.iter("mesh"):
        name = mesh.get("filename", "")
        path = base / name.removeprefix(PACKAGE_PREFIX) if name.startswith(PACKAGE_PREFIX) else None
        if path is None or not path.is_file():
            raise ClothlabError(f"mesh {name!r} not found under {base}")
        mesh.set("filename", str(mesh_as_stl(path)))
