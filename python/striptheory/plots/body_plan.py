"""Matplotlib figures. Uses whatever backend is active; the command line selects Agg."""

from __future__ import annotations

import numpy as np


def body_plan(hull, ax=None, draught: float | None = None, trim: float = 0.0, *, color="k",
              waterline_color="tab:blue", linewidth=0.8, labels: bool = True):
    """Draw the body plan of ``hull``: stations forward of Lpp/2 on the right (y > 0), those aft of
    it mirrored on the left, as is customary. With ``draught`` (m) the waterline is drawn: a
    horizontal line at the mean draught, and with ``trim`` the local waterline heights at the ends.
    Axes are y (m, port to the right for the fore body) and z (m above base), equal scale.
    With ``labels`` each station is labelled at its top by its number from the AP (0, 1, ...) and
    its x (m from the AP). Demihull loops (catamaran hulls, SWATH struts and pods) are drawn closed.
    Returns the matplotlib Axes."""
    if ax is None:
        import matplotlib.pyplot as plt
        _, ax = plt.subplots(figsize=(6, 4))
    mid = 0.5 * hull.length
    for number, (x, contours) in enumerate(zip(hull.x, hull.stations)):
        side = 1.0 if x >= mid else -1.0
        for c in contours:
            if c[0, 0] != 0.0 and not np.allclose(c[0], c[-1]):
                c = np.vstack([c, c[:1]])      # a demihull or pod loop: drawn closed
            ax.plot(side * c[:, 0], c[:, 1], color=color, lw=linewidth)
        if labels and contours:
            top = max(contours, key=lambda c: float(c[:, 1].max()))
            k = int(np.argmax(top[:, 1]))
            ax.text(side * top[k, 0], top[k, 1], f"{number}: {x:.4g} m", fontsize=5, rotation=60,
                    ha="left" if side > 0 else "right", va="bottom", color="0.3")
    ax.axvline(0.0, color="0.6", lw=0.5)
    if draught is not None:
        half = max(max(float(c[:, 0].max()) for c in st) for st in hull.stations)
        h_aft, h_fwd = draught + trim / 2.0, draught - trim / 2.0
        ax.plot([-1.1 * half, 0.0], [h_aft, h_aft], color=waterline_color, lw=1.0, label="waterline")
        ax.plot([0.0, 1.1 * half], [h_fwd, h_fwd], color=waterline_color, lw=1.0)
    ax.set_aspect("equal")
    ax.set_xlabel("y (m): aft body left, fore body right")
    ax.set_ylabel("z above base (m)")
    ax.set_title(f"{hull.name}: body plan")
    return ax
