"""RAO figures of a solve() dataset (matplotlib, non-interactive).

One figure per speed: the RAO amplitude of each of the six modes with its phase lead below it,
against the wavelength ratio lambda/L, one line per wave direction; translations per wave
amplitude (m/m), rotations per wave slope (rad/rad), as in the dataset's ``rao``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np


def _pyplot():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


#: RAO amplitude (m/m or rad/rad) below which a mode counts as not excited (round-off).
NEGLIGIBLE_RAO = 1e-9


def rao_figure(ds, speed_index: int = 0, *, phase: bool = True):
    """A matplotlib Figure of the RAOs at one speed of ``ds``: for each mode its amplitude |rao|
    (titled by the mode) and, with ``phase``, below it the phase lead (deg, relative to the wave
    crest at the motion-frame origin; titled "<mode> phase"), one line per wave direction."""
    plt = _pyplot()
    length = float(ds.attrs.get("length", 1.0))
    x = ds["wavelength"].values / length
    order = np.argsort(x)
    rows = 4 if phase else 2
    fig, grid = plt.subplots(rows, 3, figsize=(12, 3.2 * rows), sharex=True, constrained_layout=True)
    speed = float(ds["speed"].values[speed_index])
    fn = float(ds["froude_number"].values[speed_index])
    for n, dof in enumerate(ds["dof"].values):
        r, c = divmod(n, 3)
        ax = grid[2 * r if phase else r, c]
        rao = ds["rao"].isel(speed=speed_index).sel(dof=dof)
        # Modes the waves do not excite (sway, roll, yaw in head seas) come out as round-off;
        # plotted on their own scale they would look like a response.
        negligible = float(np.abs(rao.values).max()) < NEGLIGIBLE_RAO
        for d, direction in enumerate(ds["wave_direction"].values):
            values = rao.isel(wave_direction=d).values[order]
            if negligible:
                values = np.zeros_like(values)
            ax.plot(x[order], np.abs(values), marker=".", label=f"{direction:g} deg")
            if phase:
                grid[2 * r + 1, c].plot(x[order], np.degrees(np.angle(values)), marker=".", ls="none" if negligible else "-")
        panels = [(ax, "rad/rad (per slope)" if dof in ("roll", "pitch", "yaw") else "m/m", str(dof))]
        if phase:
            panels.append((grid[2 * r + 1, c], "phase lead (deg)", f"{dof} phase"))
            grid[2 * r + 1, c].set_ylim(-185, 185)
            grid[2 * r + 1, c].set_yticks([-180, -90, 0, 90, 180])
        if negligible:
            ax.set_ylim(-0.05, 1.0)
            ax.text(0.5, 0.5, "not excited", transform=ax.transAxes, ha="center", color="0.4")
        for panel, unit, title in panels:
            panel.set_title(title)
            panel.set_ylabel(unit)
            panel.grid(True, alpha=0.3)
    for ax in grid[-1]:
        ax.set_xlabel("wavelength / L")
    grid[0, 0].legend(title="wave direction", fontsize=8)
    fig.suptitle(f"{ds.attrs.get('hull', '')} RAOs: U = {speed:.3g} m/s, Fn = {fn:.3f} "
                 "(phase: lead on the wave crest at the origin)")
    return fig


def write_rao_plots(ds, directory, stem: str = "results") -> list[Path]:
    """Write one PNG of RAO amplitudes and phases per speed into ``directory``, named
    ``<stem>_rao_speed<i>.png`` as ``striptheory plot`` names them (stem: the results file's);
    returns the file paths."""
    plt = _pyplot()
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    paths = []
    for s in range(ds.sizes["speed"]):
        fig = rao_figure(ds, s)
        path = directory / f"{stem}_rao_speed{s}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)
    return paths
