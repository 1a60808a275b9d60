"""Case: a hull in a loading condition with the speeds, headings and frequencies to solve.

Read from a TOML case file (schema and example in docs/case-file.md) with :meth:`Case.read`, or built
in code with ``Case(hull=..., draught=..., mass=..., speeds=..., wave_directions=..., omega=...)``.
Every value is validated; errors name the file, the key, the value and what was expected.

Units: m, kg, s; speeds in m/s, wave directions in degrees (180 head seas, 90 waves from starboard,
0 following; docs/conventions.md), wave frequencies omega in rad/s (absolute, not encounter).
"""

from __future__ import annotations

import math
import tomllib
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from striptheory.errors import InputError
from striptheory.geometry.formats import read_text
from striptheory.geometry.limits import check_count
from striptheory.geometry.hull import Hull
from striptheory.geometry.hydrostatics import MassProperties, motion_frame_origin, restoring_matrix

BUILTIN_HULLS = ("wigley1", "wigley2", "wigley3", "wigley4", "box")
_TABLES = {
    "hull": {"file", "builtin", "format", "name", "draught", "trim", "scale", "scale_x", "scale_y",
             "scale_z", "lpp", "length", "beam", "depth", "allow_outside_folder",
             "x_ap", "z_baseline", "stations", "axes"},
    "mass": {"mass", "kg", "lcg", "radii_of_gyration", "inertia"},
    "environment": {"rho", "g", "depth"},
    "conditions": {"speeds", "froude_numbers", "wave_directions", "omega", "wavelength_over_length"},
    "roll_damping": None,     # free-form: the roll-damping module validates its parameters
    "crossflow_drag": {"cd_vertical", "cd_lateral", "wave_amplitude", "sea"},
    "fins": None,
    "points": None,
    "output": {"file", "plots"},
    "operability": None,      # validated by workflow.operability (docs/operability.md)
    "time_domain": None,      # free-form: striptheory.workflow.simulate validates it
}
ROLL_DAMPING_METHODS = ("ikeda", "linear", "none")

# Size limits (docs/case-file.md, "Limits"): far above what a seakeeping study needs, they stop a
# typo (omega.num = 1000000000) from running for hours or exhausting the memory.
MAX_SPEEDS = 100
MAX_WAVE_DIRECTIONS = 361
MAX_FREQUENCIES = 1000
#: speeds x wave directions x frequencies: the equations of motion are solved for every one
MAX_CONDITIONS = 50_000
#: [[points]] for point motions and relative motion
MAX_POINTS = 1000
#: Plausibility of the loading (docs/case-file.md, "[mass]"): a mass further than this fraction from
#: the displacement at the draught is no floating condition (a unit slip, kg vs t, or a wrong
#: draught); between 0.5 % and this the restoring matrix warns that the hull is not at rest.
MAX_MASS_MISMATCH = 0.2


class Point(NamedTuple):
    """A named hull point, hull frame (x from AP, y port, z above base), m."""

    name: str
    x: float
    y: float
    z: float


def wave_frequency_from_wavelength(wavelength, g: float = 9.81, water_depth: float = math.inf):
    """Wave frequency omega (rad/s) of waves of length ``wavelength`` (m): omega^2 = g k tanh(k h)."""
    k = 2.0 * np.pi / np.asarray(wavelength, dtype=float)
    return np.sqrt(g * k * (np.tanh(k * water_depth) if math.isfinite(water_depth) else 1.0))


def _fail(where, key, value, expected):
    raise InputError(f"{where}{key} = {value!r}: expected {expected}")


def _number(where, key, value, *, positive=False, nonnegative=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        _fail(where, key, value, "a finite number")
    if positive and not value > 0:
        _fail(where, key, value, "a number > 0")
    if nonnegative and value < 0:
        _fail(where, key, value, "a number >= 0")
    return float(value)


def _numbers(where, key, value, *, positive=False, nonnegative=False, what="numbers", most=None):
    """The list (or one number) ``value`` as an array; ``most``: (limit, its constant's name)."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        value = [value]
    if not isinstance(value, (list, tuple, np.ndarray)) or len(value) == 0:
        _fail(where, key, value, f"a non-empty list of {what}")
    if most is not None:
        _check_size(where, key, len(value), *most)
    out = np.array([_number(where, f"{key}[{i}]", v, positive=positive, nonnegative=nonnegative)
                    for i, v in enumerate(value)])
    return out


def _check_size(where, key, count, limit, name):
    check_count(f"{where}{key}: ", "values", count, limit, f"striptheory.workflow.case.{name}")


def _check_conditions(where, speeds, directions, omega):
    count = len(speeds) * len(directions) * len(omega)
    check_count(where, f"conditions ({len(speeds)} speeds x {len(directions)} wave directions x "
                f"{len(omega)} frequencies)", count, MAX_CONDITIONS,
                "striptheory.workflow.case.MAX_CONDITIONS")


@dataclass
class Case:
    """A solvable case. Fields (SI units):

    ``hull`` (Hull), ``draught`` (mean draught at Lpp/2, m), ``trim`` (m, by the stern +),
    ``mass`` (MassProperties, cog in the hull frame), ``rho`` (kg/m^3), ``g`` (m/s^2),
    ``water_depth`` (m, ``inf`` for deep water), ``speeds`` (m/s), ``wave_directions`` (deg),
    ``omega`` (wave frequencies, rad/s), ``roll_damping`` (dict, method and parameters), ``fins``
    (list of raw fin tables, validated by the fins module), ``points`` (list of Point),
    ``output`` (dict: ``file`` path or None, ``plots`` bool), ``path`` (the case file, or None).
    """

    hull: Hull
    draught: float
    mass: MassProperties
    speeds: Any
    wave_directions: Any
    omega: Any
    trim: float = 0.0
    rho: float = 1025.0
    g: float = 9.81
    water_depth: float = math.inf
    roll_damping: dict = field(default_factory=dict)
    crossflow_drag: dict = field(default_factory=dict)
    fins: list = field(default_factory=list)
    points: list = field(default_factory=list)
    output: dict = field(default_factory=dict)
    path: Path | None = None
    time_domain: dict = field(default_factory=dict)

    def __post_init__(self):
        where = f"{self.path}: " if self.path else ""
        if not isinstance(self.hull, Hull):
            _fail(where, "hull", self.hull, "a striptheory.Hull")
        if not isinstance(self.mass, MassProperties):
            _fail(where, "mass", self.mass, "a MassProperties")
        self.draught = _number(where, "draught", self.draught, positive=True)
        self.trim = _number(where, "trim", self.trim)
        self.rho = _number(where, "rho", self.rho, positive=True)
        self.g = _number(where, "g", self.g, positive=True)
        if not (isinstance(self.water_depth, (int, float)) and self.water_depth > 0):
            _fail(where, "water_depth", self.water_depth, "a depth > 0 in m, or inf")
        self.water_depth = float(self.water_depth)
        self.speeds = _numbers(where, "speeds", self.speeds, nonnegative=True, what="speeds >= 0 in m/s",
                               most=(MAX_SPEEDS, "MAX_SPEEDS"))
        self.wave_directions = _numbers(where, "wave_directions", self.wave_directions,
                                        what="wave directions in degrees",
                                        most=(MAX_WAVE_DIRECTIONS, "MAX_WAVE_DIRECTIONS"))
        self.omega = _numbers(where, "omega", self.omega, positive=True, what="wave frequencies > 0 in rad/s",
                              most=(MAX_FREQUENCIES, "MAX_FREQUENCIES"))
        _check_conditions(where, self.speeds, self.wave_directions, self.omega)
        self.hull._check_draught(self.draught, self.trim)
        self._check_loading(where)
        _check_size(where, "points", len(self.points), MAX_POINTS, "MAX_POINTS")
        self.points = [p if isinstance(p, Point) else Point(*p) for p in self.points]
        self.output = {"file": None, "plots": True, **(self.output or {})}
        self.roll_damping = dict(self.roll_damping or {})
        self.fins = list(self.fins or [])
        self.time_domain = dict(self.time_domain or {})

    def _check_loading(self, where):
        """Refuse a loading no floating ship can have (mass far from the displacement, centre of
        gravity outside the hull's length); warn when GM_T < 0 (the ship capsizes: the roll results
        describe no upright ship)."""
        hs = self.hydrostatics()
        mass, (lcg, _, kg) = self.mass.mass, self.mass.cog
        if abs(mass / hs.displacement - 1.0) > MAX_MASS_MISMATCH:
            raise InputError(
                f"{where}[mass] mass = {mass:g} kg is {mass / hs.displacement:.3g} times the displacement "
                f"{hs.displacement:g} kg at draught {self.draught:g} m (trim {self.trim:g} m, rho "
                f"{self.rho:g} kg/m^3); expected within {MAX_MASS_MISMATCH:.0%} of it (a floating ship weighs "
                f"what it displaces; mass is in kg): give the right mass or draught, or mass = "
                f"\"from_displacement\" or draught = \"from_mass\"")
        x_aft, x_fwd = float(self.hull.x[0]), float(self.hull.x[-1])
        if not x_aft <= lcg <= x_fwd:
            raise InputError(f"{where}[mass] lcg = {lcg:g} m: expected a position within the hull's "
                             f"stations, {x_aft:g} .. {x_fwd:g} m from the AP (the LCB is {hs.lcb:g} m)")
        if hs.gm_t < 0:
            warnings.warn(f"{where}GM_T = {hs.gm_t:.4g} m is negative (KMt {hs.kmt:.4g} m, KG {kg:.4g} m): "
                          f"the ship is unstable in roll at this loading, it has no roll natural period "
                          f"and its roll response describes no upright ship; expected KG below KMt",
                          stacklevel=4)

    # -- derived quantities -------------------------------------------------------------------

    @property
    def froude_numbers(self) -> np.ndarray:
        """U / sqrt(g Lpp) for each speed."""
        return self.speeds / math.sqrt(self.g * self.hull.length)

    def hydrostatics(self):
        """Hydrostatics of the hull in this condition, GM from the case's KG."""
        return self.hull.hydrostatics(self.draught, self.trim, rho=self.rho, g=self.g, kg=self.mass.cog[2])

    def motion_origin(self) -> np.ndarray:
        """Hull-frame position of the motion-frame origin (waterplane above the cog), m."""
        return motion_frame_origin(self.hull, self.draught, self.trim, self.mass)

    def mass_matrix(self) -> np.ndarray:
        """6x6 rigid-body mass matrix about the motion-frame origin."""
        return self.mass.mass_matrix(self.motion_origin())

    def restoring_matrix(self) -> np.ndarray:
        """6x6 restoring matrix in the motion frame (see hull.restoring_matrix)."""
        return restoring_matrix(self.hull, self.draught, self.trim, self.mass, rho=self.rho, g=self.g)

    # -- reading ------------------------------------------------------------------------------

    def results_path(self, allow_outside_folder: bool = False) -> Path:
        """Where ``striptheory run`` writes without ``-o``: the ``[output] file`` (relative to the
        case file), else CASE.nc beside the case file. A case file names only files in its own
        folder or below it (a case from elsewhere must not choose where to write) unless
        ``allow_outside_folder``."""
        if self.path is None:
            raise InputError("a case built in code has no case file: give the results file")
        if not self.output.get("file"):
            return self.path.with_suffix(".nc")
        target = Path(self.output["file"])
        if not allow_outside_folder:
            _check_inside_folder(self.path, "[output] file", target, target,
                                 "give the results file (run -o FILE) or allow it (--allow-outside-folder)")
        return target

    @classmethod
    def read(cls, path, *, allow_outside_folder: bool = False) -> "Case":
        """Read and validate a TOML case file (docs/case-file.md). Its hull file must be in the
        case file's folder or below it, unless ``allow_outside_folder`` or the case's
        ``[hull] allow_outside_folder = true`` allows any path."""
        path = Path(path)
        if not path.is_file():
            raise InputError(f"{path}: no such case file")
        try:
            data = tomllib.loads(read_text(path, "case file"))
        except tomllib.TOMLDecodeError as exc:
            raise InputError(f"{path}: not valid TOML: {exc}") from None
        where = f"{path}: "
        for table, value in data.items():
            if table not in _TABLES:
                raise InputError(f"{where}unknown table [{table}]; expected one of "
                                 f"{', '.join('[' + t + ']' for t in _TABLES)}")
            allowed = _TABLES[table]
            if allowed is not None:
                if not isinstance(value, dict):
                    _fail(where, f"[{table}]", value, "a table")
                for key in value:
                    if key not in allowed:
                        raise InputError(f"{where}[{table}] has unknown key {key!r}; expected one of "
                                         f"{', '.join(sorted(allowed))}")
        for required in ("hull", "mass", "conditions"):
            if required not in data:
                raise InputError(f"{where}missing table [{required}]")
        env = data.get("environment", {})
        rho = _number(where, "[environment] rho", env.get("rho", 1025.0), positive=True)
        g = _number(where, "[environment] g", env.get("g", 9.81), positive=True)
        depth = env.get("depth", "infinite")
        if depth in ("infinite", "inf"):
            water_depth = math.inf
        else:
            water_depth = _number(where, "[environment] depth", depth, positive=True)

        hull, draught, trim = _read_hull_table(path, where, data["hull"], allow_outside_folder)
        mass, draught = _read_mass_table(where, data["mass"], hull, draught, trim, rho)
        speeds, directions, omega = _read_conditions(where, data["conditions"], hull, g, water_depth)
        roll = data.get("roll_damping", {})
        if not isinstance(roll, dict):
            _fail(where, "[roll_damping]", roll, "a table")
        if "method" in roll and roll["method"] not in ROLL_DAMPING_METHODS:
            _fail(where, "[roll_damping] method", roll["method"], f"one of {ROLL_DAMPING_METHODS}")
        drag = dict(data.get("crossflow_drag", {}))
        for key, value in drag.items():
            if key == "sea":
                drag[key] = _read_drag_sea(where, value)
                continue
            drag[key] = _number(where, f"[crossflow_drag] {key}", value, positive=key == "wave_amplitude",
                                nonnegative=True)
        fins = data.get("fins", [])
        if not isinstance(fins, list) or not all(isinstance(f, dict) for f in fins):
            _fail(where, "[[fins]]", fins, "an array of tables ([[fins]] entries)")
        points = _read_points(where, data.get("points", []))
        output = dict(data.get("output", {}))
        if "file" in output:
            if not isinstance(output["file"], str) or not output["file"]:
                _fail(where, "[output] file", output["file"], "a file name")
            output["file"] = path.parent / output["file"]
        if "plots" in output and not isinstance(output["plots"], bool):
            _fail(where, "[output] plots", output["plots"], "true or false")
        return cls(hull=hull, draught=draught, trim=trim, mass=mass, speeds=speeds,
                   wave_directions=directions, omega=omega, rho=rho, g=g, water_depth=water_depth,
                   roll_damping=roll, crossflow_drag=drag, fins=fins, points=points, output=output, path=path,
                   time_domain=_read_time_domain_table(where, data.get("time_domain", {})))


def _read_time_domain_table(where, table):
    if not isinstance(table, dict):
        _fail(where, "[time_domain]", table, "a table (docs/case-file.md)")
    return table


def _check_inside_folder(case_path, key, value, target, otherwise):
    """Refuse ``target`` (the path ``key = value`` of a case file names) outside the case file's
    folder: an absolute path, a climb with '..' or a symbolic link out of it. The refusal never
    says whether the file exists, and nothing of it is read."""
    if not is_inside_folder(case_path, target):
        raise InputError(f"{case_path}: {key} = {str(value)!r} is outside the case file's folder "
                         f"{Path(case_path).parent.resolve()}; expected a file in that folder or below "
                         f"it, or {otherwise}")


def is_inside_folder(case_path, target) -> bool:
    """True when ``target`` (symbolic links followed) lies in the folder of ``case_path`` or below."""
    return Path(target).resolve().is_relative_to(Path(case_path).parent.resolve())


def _read_hull_table(path, where, table, allow_outside_folder=False):
    has_file, has_builtin = "file" in table, "builtin" in table
    if has_file == has_builtin:
        raise InputError(f"{where}[hull] needs exactly one of 'file' (a hull file relative to the case "
                         f"file) or 'builtin' (one of {', '.join(BUILTIN_HULLS)})")
    if has_file:
        name = table["file"]
        if not isinstance(name, str) or not name:
            _fail(where, "[hull] file", name, "a file name")
        hull_path = path.parent / name
        allowed = table.get("allow_outside_folder", False)
        if not isinstance(allowed, bool):
            _fail(where, "[hull] allow_outside_folder", allowed, "true or false")
        if not (allowed or allow_outside_folder):
            _check_inside_folder(path, "[hull] file", name, hull_path, "allow it with [hull] allow_outside_folder = "
                                 "true (or the command line's --allow-outside-folder)")
        if not hull_path.is_file():
            raise InputError(f"{where}[hull] file = {name!r}: no such file ({hull_path})")
        kwargs = {}
        if "format" in table:
            kwargs["format"] = table["format"]
        hull = _read_hull_file(where, table, hull_path, kwargs)
        if "lpp" in table:
            lpp = _number(where, "[hull] lpp", table["lpp"], positive=True)
            hull = Hull(hull.x, hull.stations, length=lpp, name=hull.name, source=hull.source,
                        metadata=hull.metadata)
    else:
        builtin = table["builtin"]
        if builtin not in BUILTIN_HULLS:
            _fail(where, "[hull] builtin", builtin, f"one of {', '.join(BUILTIN_HULLS)}")
        if builtin == "box":
            dims = []
            for key in ("length", "beam", "depth"):
                if key not in table:
                    raise InputError(f"{where}[hull] builtin = 'box' needs {key} (m)")
                dims.append(_number(where, f"[hull] {key}", table[key], positive=True))
            hull = Hull.box(*dims)
        else:
            hull = Hull.wigley(int(builtin[-1]))
    if "scale" in table or any(k in table for k in ("scale_x", "scale_y", "scale_z")):
        s = _number(where, "[hull] scale", table.get("scale", 1.0), positive=True)
        sx = _number(where, "[hull] scale_x", table.get("scale_x", s), positive=True)
        sy = _number(where, "[hull] scale_y", table.get("scale_y", s), positive=True)
        sz = _number(where, "[hull] scale_z", table.get("scale_z", s), positive=True)
        hull = hull.scaled(sx, sy, sz)
    if "name" in table:
        hull.name = str(table["name"])
    if "draught" not in table:
        raise InputError(f"{where}[hull] needs draught (mean draught at Lpp/2, m, or \"from_mass\")")
    trim = _number(where, "[hull] trim", table.get("trim", 0.0))
    if table["draught"] == "from_mass":
        return hull, None, trim
    draught = _number(where, "[hull] draught", table["draught"], positive=True)
    try:
        hull._check_draught(draught, trim)
    except InputError as exc:
        raise InputError(f"{where}[hull] draught = {draught!r}, trim = {trim!r}: {exc}") from None
    return hull, draught, trim


#: [hull] keys placing a file's own frame in the hull frame, and the formats they apply to
FRAME_KEYS = {"x_ap": ("pdstrip", "mesh"), "z_baseline": ("pdstrip", "mesh"), "stations": ("mesh",),
              "axes": ("mesh",)}
MESH_AXES = ("x_forward", "x_aft")


def _read_hull_file(where, table, hull_path, kwargs):
    """The hull of ``[hull] file`` with the file-frame keys (docs/case-file.md): ``x_ap`` and
    ``z_baseline`` (file coordinates of the AP and the baseline: PDStrip files and meshes),
    ``stations`` (mesh: a count or the file-x positions to cut), ``axes`` (mesh: "x_forward", or
    "x_aft" for a mesh with x towards the stern and y to starboard, turned 180 deg about z)."""
    from striptheory.geometry import formats, meshes

    given = [key for key in FRAME_KEYS if key in table]
    if not given:
        return Hull.read(hull_path, **kwargs)
    fmt = kwargs.get("format") or ("mesh" if hull_path.suffix.lower() in meshes.MESH_SUFFIXES
                                   else formats._sniff(hull_path))
    for key in given:
        if fmt not in FRAME_KEYS[key]:
            raise InputError(f"{where}[hull] {key} = {table[key]!r}: applies to {' and '.join(FRAME_KEYS[key])} "
                             f"files; {hull_path.name} is a {fmt!r} file (its frame is the hull frame)")
    frame = {key: _number(where, f"[hull] {key}", table[key]) for key in ("x_ap", "z_baseline") if key in table}
    if "stations" in table:
        value = table["stations"]
        frame["stations"] = (int(value) if isinstance(value, int) and not isinstance(value, bool)
                             else _numbers(where, "[hull] stations", value, what="mesh x positions (m)"))
    axes = table.get("axes", "x_forward")
    if axes not in MESH_AXES:
        _fail(where, "[hull] axes", axes, f"one of {MESH_AXES}")
    if axes == "x_aft":
        import trimesh

        mesh = trimesh.load(hull_path, force="mesh")
        mesh.apply_transform(np.diag([-1.0, -1.0, 1.0, 1.0]))   # x aft, y starboard -> x forward, y port
        if "x_ap" in frame:
            frame["x_ap"] = -frame["x_ap"]
        if "stations" in frame and np.ndim(frame["stations"]) > 0:
            frame["stations"] = -np.asarray(frame["stations"])[::-1]
        hull = Hull.from_mesh(mesh, **frame)
        hull.name, hull.source = hull_path.stem, str(hull_path)
        return hull
    kwargs = {key: value for key, value in kwargs.items() if key != "format"}
    return Hull.read(hull_path, format=fmt, **frame, **kwargs)


def _read_drag_sea(where: str, value) -> dict:
    """[crossflow_drag] sea = { hs = .., tp = .., gamma = .. }: the long-crested JONSWAP sea (m, s;
    gamma 1 = Bretschneider, the default) on whose velocity statistics the drag is linearised."""
    if not isinstance(value, dict):
        _fail(where, "[crossflow_drag] sea", value, "a table { hs = .., tp = .., gamma = .. } (m, s, -)")
    unknown = sorted(set(value) - {"hs", "tp", "gamma"})
    if unknown:
        _fail(where, "[crossflow_drag] sea", value, f"the keys hs, tp and gamma only, not {unknown}")
    for key in ("hs", "tp"):
        if key not in value:
            _fail(where, "[crossflow_drag] sea", value, f"{key} (the table needs hs in m and tp in s)")
    sea = {key: _number(where, f"[crossflow_drag] sea.{key}", value[key], positive=True)
           for key in ("hs", "tp")}
    sea["gamma"] = _number(where, "[crossflow_drag] sea.gamma", value.get("gamma", 1.0), positive=True)
    if sea["gamma"] < 1.0:
        _fail(where, "[crossflow_drag] sea.gamma", sea["gamma"], "a JONSWAP peak enhancement >= 1")
    return sea


def _read_mass_table(where, table, hull, draught, trim, rho):
    """MassProperties of the [mass] table and the draught (solved from the mass if it was None)."""
    if "mass" not in table:
        raise InputError(f"{where}[mass] needs mass (kg) or mass = \"from_displacement\"")
    if "kg" not in table:
        raise InputError(f"{where}[mass] needs kg (VCG above base, m)")
    if table["mass"] == "from_displacement":
        if draught is None:
            raise InputError(f"{where}[hull] draught = \"from_mass\" needs a [mass] mass in kg, "
                             f"not \"from_displacement\"")
        mass = hull.hydrostatics(draught, trim, rho=rho).displacement
    elif isinstance(table["mass"], str):
        _fail(where, "[mass] mass", table["mass"], "a mass in kg or \"from_displacement\"")
    else:
        mass = _number(where, "[mass] mass", table["mass"], positive=True)
    if draught is None:
        try:
            draught = hull.draught_for_displacement(mass, rho=rho, trim=trim)
        except InputError as exc:
            raise InputError(f"{where}[hull] draught = \"from_mass\", [mass] mass = {mass!r}: {exc}") from None
    hs = hull.hydrostatics(draught, trim, rho=rho)
    kg = _number(where, "[mass] kg", table["kg"])
    lcg = _number(where, "[mass] lcg", table["lcg"]) if "lcg" in table else hs.lcb
    cog = [lcg, 0.0, kg]
    has_radii, has_inertia = "radii_of_gyration" in table, "inertia" in table
    if has_radii == has_inertia:
        raise InputError(f"{where}[mass] needs exactly one of radii_of_gyration = [kxx, kyy, kzz] (m) "
                         f"or inertia = 3x3 (kg m^2, about the cog)")
    if has_radii:
        radii = _numbers(where, "[mass] radii_of_gyration", table["radii_of_gyration"], nonnegative=True,
                         what="radii of gyration in m")
        if radii.shape != (3,):
            _fail(where, "[mass] radii_of_gyration", table["radii_of_gyration"], "three radii [kxx, kyy, kzz] in m")
        return MassProperties.from_radii(mass, cog, *radii), draught
    inertia = table["inertia"]
    try:
        matrix = np.array(inertia, dtype=float)
    except (TypeError, ValueError):
        matrix = None
    if matrix is None or matrix.shape != (3, 3) or not np.all(np.isfinite(matrix)):
        _fail(where, "[mass] inertia", inertia, "a 3x3 array of numbers in kg m^2")
    try:
        return MassProperties(mass, cog, matrix), draught
    except InputError as exc:
        raise InputError(f"{where}[mass] inertia: {exc}") from None


def _read_conditions(where, table, hull, g, water_depth):
    has_speeds, has_fn = "speeds" in table, "froude_numbers" in table
    if has_speeds == has_fn:
        raise InputError(f"{where}[conditions] needs exactly one of speeds (m/s) or froude_numbers")
    if has_speeds:
        speeds = _numbers(where, "[conditions] speeds", table["speeds"], nonnegative=True,
                          what="speeds >= 0 in m/s", most=(MAX_SPEEDS, "MAX_SPEEDS"))
    else:
        fn = _numbers(where, "[conditions] froude_numbers", table["froude_numbers"], nonnegative=True,
                      what="Froude numbers >= 0", most=(MAX_SPEEDS, "MAX_SPEEDS"))
        speeds = fn * math.sqrt(g * hull.length)
    if "wave_directions" not in table:
        raise InputError(f"{where}[conditions] needs wave_directions (deg; 180 head seas)")
    directions = _numbers(where, "[conditions] wave_directions", table["wave_directions"],
                          what="wave directions in degrees", most=(MAX_WAVE_DIRECTIONS, "MAX_WAVE_DIRECTIONS"))
    has_omega, has_wl = "omega" in table, "wavelength_over_length" in table
    if has_omega == has_wl:
        raise InputError(f"{where}[conditions] needs exactly one of omega (rad/s: a list or "
                         f"{{start, stop, num}}) or wavelength_over_length (a list)")
    if has_omega:
        om = table["omega"]
        if isinstance(om, dict):
            for key in ("start", "stop", "num"):
                if key not in om:
                    raise InputError(f"{where}[conditions] omega = {om!r}: needs {key} "
                                     f"(expected {{start, stop, num}})")
            extra = set(om) - {"start", "stop", "num"}
            if extra:
                raise InputError(f"{where}[conditions] omega has unknown key(s) {sorted(extra)}; "
                                 f"expected start, stop, num")
            start = _number(where, "[conditions] omega.start", om["start"], positive=True)
            stop = _number(where, "[conditions] omega.stop", om["stop"], positive=True)
            num = om["num"]
            if isinstance(num, bool) or not isinstance(num, int) or num < 1:
                _fail(where, "[conditions] omega.num", num, "an integer >= 1")
            # before linspace: a huge num would allocate the grid before any later check
            if num > MAX_FREQUENCIES:
                _fail(where, "[conditions] omega.num", num, f"an integer <= {MAX_FREQUENCIES} "
                      f"(striptheory.workflow.case.MAX_FREQUENCIES)")
            if stop < start:
                _fail(where, "[conditions] omega.stop", stop, f"a value >= start ({start})")
            omega = np.linspace(start, stop, num)
        else:
            omega = _numbers(where, "[conditions] omega", om, positive=True, what="frequencies > 0 in rad/s",
                             most=(MAX_FREQUENCIES, "MAX_FREQUENCIES"))
    else:
        ratio = _numbers(where, "[conditions] wavelength_over_length", table["wavelength_over_length"],
                         positive=True, what="wavelength / Lpp ratios > 0", most=(MAX_FREQUENCIES, "MAX_FREQUENCIES"))
        omega = wave_frequency_from_wavelength(ratio * hull.length, g, water_depth)
    return speeds, directions, omega


def _read_points(where, points):
    if not isinstance(points, list):
        _fail(where, "[[points]]", points, "an array of tables with name, x, y, z")
    _check_size(where, "[[points]]", len(points), MAX_POINTS, "MAX_POINTS")
    out = []
    for i, p in enumerate(points):
        if not isinstance(p, dict):
            _fail(where, f"[[points]] entry {i}", p, "a table with name, x, y, z")
        for key in ("name", "x", "y", "z"):
            if key not in p:
                raise InputError(f"{where}[[points]] entry {i} lacks {key!r}; expected name, x, y, z (m, hull frame)")
        extra = set(p) - {"name", "x", "y", "z"}
        if extra:
            raise InputError(f"{where}[[points]] entry {i} has unknown key(s) {sorted(extra)}")
        out.append(Point(str(p["name"]), *(_number(where, f"[[points]] {p['name']}.{k}", p[k])
                                           for k in ("x", "y", "z"))))
    return out
