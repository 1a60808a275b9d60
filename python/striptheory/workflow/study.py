"""Design studies: case files generated from one parent hull and one template case.

``make_study`` writes, for each combination of the factors (``variants``), the varied hull
(station-points CSV, by striptheory.geometry.variation) and a case file from the template with the
draught, KG, radii of gyration and point positions scaled, and the variant kept in equilibrium
(``EQUILIBRIUM``: by default its mass follows its displacement; or its draught follows its mass),
which each case file states in its header; ready for ``striptheory batch``. ``case_toml`` writes a
case dictionary back as TOML. Units: m; factors are dimensionless.
"""

from __future__ import annotations

import copy
import dataclasses
import itertools
import json
import math
import tomllib
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

from striptheory.errors import InputError
from striptheory.geometry.formats import read_text
from striptheory.geometry.hull import Hull
from striptheory.geometry.variation import vary_hull


def _toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        value = float(value)
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)  # a JSON string is a valid TOML basic string
    if isinstance(value, Path):
        return json.dumps(str(value))
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{_toml_key(k)} = {_toml_value(v)}" for k, v in value.items()) + " }"
    if isinstance(value, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise InputError(f"case_toml: cannot write {value!r} ({type(value).__name__}) to TOML")


def _toml_key(key) -> str:
    key = str(key)
    return key if key.replace("_", "").replace("-", "").isalnum() else json.dumps(key)


def case_toml(data: dict) -> str:
    """TOML text of a case-file dictionary (the layout tomllib reads back): top-level tables,
    arrays of tables (``[[fins]]``, ``[[points]]``), inline tables for nested dictionaries."""
    lines: list[str] = []
    plain = {k: v for k, v in data.items() if not isinstance(v, (dict, list))}
    for key, value in plain.items():
        lines.append(f"{_toml_key(key)} = {_toml_value(value)}")
    for key, value in data.items():
        if isinstance(value, dict):
            lines += ["", f"[{_toml_key(key)}]"]
            lines += [f"{_toml_key(k)} = {_toml_value(v)}" for k, v in value.items()]
        elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            for entry in value:
                lines += ["", f"[[{_toml_key(key)}]]"]
                lines += [f"{_toml_key(k)} = {_toml_value(v)}" for k, v in entry.items()]
        elif isinstance(value, list):
            lines.append(f"{_toml_key(key)} = {_toml_value(value)}")
    return "\n".join(lines).lstrip("\n") + "\n"


EQUILIBRIUM_NOTES = {
    "mass": "mass follows displacement (mass = \"from_displacement\": the varied hull's displacement at the "
            "scaled draught)",
    "draught": "draught follows mass (draught = \"from_mass\": the varied hull floats at the parent's mass "
               "times the volume factor)",
    "none": "mass scaled by the volume factor and draught by the draught factor; they may differ (the case warns)",
}


@dataclasses.dataclass(frozen=True)
class Variant:
    """One member of a study: factors on length, beam and draught, and a prismatic change."""

    length: float = 1.0
    beam: float = 1.0
    draught: float = 1.0
    delta_cp: float = 0.0

    @property
    def name(self) -> str:
        """File-name-safe label, e.g. ``L1.050_B0.950_T1.000_dCp+0.010``."""
        return (f"L{self.length:.3f}_B{self.beam:.3f}_T{self.draught:.3f}"
                f"_dCp{self.delta_cp:+.3f}")


def variants(length: Iterable[float] = (1.0,), beam: Iterable[float] = (1.0,),
             draught: Iterable[float] = (1.0,), delta_cp: Iterable[float] = (0.0,)) -> list[Variant]:
    """Every combination of the given factors (a full factorial study)."""
    return [Variant(*combo) for combo in itertools.product(length, beam, draught, delta_cp)]


#: How a variant keeps its hull in equilibrium (mass = displacement at the draught):
#: "mass" follows the varied hull's displacement at the scaled draught (mass = "from_displacement");
#: "draught" follows the scaled mass (draught = "from_mass"); "none" scales both and leaves any
#: difference (the case warns when it exceeds 0.5 %).
EQUILIBRIUM = ("mass", "draught", "none")


def varied_case_table(template: dict, variant: Variant, hull_file: str, *, equilibrium: str = "mass",
                      parent_mass: float | None = None) -> dict:
    """The template case dictionary for ``variant``: hull file, draught and trim by the draught
    factor; KG by the draught factor; LCG by the length factor (dropped, i.e. at the new LCB, when
    the prismatic changes); radii (kxx, kyy, kzz) by (beam, length, length); an explicit mass by
    the volume factor (an inertia matrix is refused: give radii); points by the three
    factors (x, y, z). Speeds given as Froude numbers and wavelength ratios follow the new Lpp;
    speeds in m/s and frequencies in rad/s are kept. ``equilibrium`` (``EQUILIBRIUM``) then makes
    mass and displacement agree: the mass follows the varied hull's displacement ("mass",
    default), or the draught follows the scaled mass ("draught"; ``parent_mass`` in kg when the
    template's mass is "from_displacement"), or neither ("none")."""
    sx, sy, sz = variant.length, variant.beam, variant.draught
    data = copy.deepcopy(template)
    hull = data.get("hull", {})
    for key in ("builtin", "length", "beam", "depth", "scale", "scale_x", "scale_y", "scale_z", "lpp"):
        hull.pop(key, None)
    hull["file"] = hull_file
    if "draught" in hull:
        hull["draught"] = float(hull["draught"]) * sz
    if "trim" in hull:
        hull["trim"] = float(hull["trim"]) * sz
    mass = data.get("mass", {})
    if isinstance(mass.get("mass"), (int, float)):
        mass["mass"] = float(mass["mass"]) * sx * sy * sz
    if "kg" in mass:
        mass["kg"] = float(mass["kg"]) * sz
    if "lcg" in mass:
        if variant.delta_cp:
            mass.pop("lcg")
        else:
            mass["lcg"] = float(mass["lcg"]) * sx
    if "radii_of_gyration" in mass:
        kxx, kyy, kzz = mass["radii_of_gyration"]
        mass["radii_of_gyration"] = [kxx * sy, kyy * sx, kzz * sx]
    if "inertia" in mass:
        # I_xx = int (y^2 + z^2) dm mixes two factors: the split is not in the matrix
        raise InputError("make_study: the template gives [mass] inertia; a study scales the radii of "
                         "gyration, so give radii_of_gyration = [kxx, kyy, kzz] (m) instead")
    points = data.get("points", [])
    for p in points:
        p["x"], p["y"], p["z"] = float(p["x"]) * sx, float(p["y"]) * sy, float(p["z"]) * sz
    data.pop("output", None)
    if equilibrium not in EQUILIBRIUM:
        raise InputError(f"make_study: equilibrium = {equilibrium!r}; expected one of {EQUILIBRIUM}")
    if equilibrium == "mass":
        mass["mass"] = "from_displacement"
    elif equilibrium == "draught":
        if not isinstance(mass.get("mass"), (int, float)):
            if parent_mass is None:
                raise InputError("make_study: equilibrium = 'draught' needs the parent's mass in kg (the "
                                 "template's [mass] mass, or parent_mass)")
            mass["mass"] = float(parent_mass) * sx * sy * sz
        hull["draught"] = "from_mass"
    return data


def make_study(parent: Hull | str | Path, template: str | Path, folder: str | Path,
               study: Sequence[Variant], *, equilibrium: str = "mass") -> list[Path]:
    """Write one sub-folder per variant into ``folder`` with ``hull.csv`` (the varied hull) and
    ``case.toml`` (the template, varied: see ``varied_case_table``; its header states how the
    variant is kept in equilibrium).

    Parameters
    ----------
    parent : Hull or hull file; its design draught is the template's [hull] draught.
    template : the case file varied.
    folder : where the variants' sub-folders go.
    study : the variants (``variants``).
    equilibrium : "mass" (mass = the varied hull's displacement), "draught" (the draught at which
        the varied hull floats at the scaled mass) or "none" (both scaled; a warning if they differ).

    Returns
    -------
    list of Path: the case files, ready for ``striptheory batch FOLDER``."""
    template = Path(template)
    if not template.is_file():
        raise InputError(f"{template}: no such case template")
    try:
        table = tomllib.loads(read_text(template, "case template"))
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{template}: not valid TOML: {exc}") from None
    hull_table = table.get("hull", {})
    if "draught" not in hull_table:
        raise InputError(f"{template}: [hull] needs draught (m): the design draught of the study")
    design_draught = float(hull_table["draught"])
    trim = float(hull_table.get("trim", 0.0))
    if not isinstance(parent, Hull):
        parent = Hull.read(parent)
    if equilibrium not in EQUILIBRIUM:
        raise InputError(f"make_study: equilibrium = {equilibrium!r}; expected one of {EQUILIBRIUM}")
    rho = float(table.get("environment", {}).get("rho", 1025.0))
    parent_mass = parent.hydrostatics(design_draught, trim, rho=rho).displacement
    if not study:
        raise InputError("make_study: no variants given")
    folder = Path(folder)
    paths = []
    names = [v.name for v in study]
    if len(set(names)) != len(names):
        raise InputError("make_study: two variants have the same factors")
    for variant in study:
        hull = vary_hull(parent, length=variant.length, beam=variant.beam, draught=variant.draught,
                         delta_cp=variant.delta_cp, design_draught=design_draught, trim=trim)
        hull.name = f"{parent.name} {variant.name}"
        hull.metadata = {**parent.metadata, "header": list(parent.metadata.get("header", [])) + [
            f"variant of {parent.name}: length x {variant.length:g}, beam x {variant.beam:g}, "
            f"draught x {variant.draught:g}, delta Cp {variant.delta_cp:+g} (striptheory.geometry.variation)"]}
        sub = folder / variant.name
        sub.mkdir(parents=True, exist_ok=True)
        hull.write(sub / "hull.csv")
        case = varied_case_table(table, variant, "hull.csv", equilibrium=equilibrium, parent_mass=parent_mass)
        (sub / "case.toml").write_text(
            f"# {variant.name}: generated by striptheory.workflow.study.make_study from {template.name}\n"
            f"# equilibrium: {EQUILIBRIUM_NOTES[equilibrium]}\n"
            + case_toml(case))
        paths.append(sub / "case.toml")
    return paths
