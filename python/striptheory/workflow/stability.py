"""Static heave-pitch stability at speed: the Munk moment against the restoring and the fins.

In Salvesen-Tuck-Faltinsen strip theory the pitch added inertia carries U^2/omega_e^2 A33^0
(THEORY.md section 3): in -omega_e^2 A55 eta5 it is a pitch stiffness -U^2 A33^0, frequency
independent, the Munk moment of a slender body at an angle of attack (THEORY.md section 8). A
SWATH's small waterplane makes C55 small, so at speed C55 - U^2 A33^0 can fall towards or below
zero; fins aft of the centre of gravity add a positive pitch stiffness ~U^2 (docs/fins.md: dC =
-m (rho/2) U^2 A CLa P R^T). Static (divergence) stability of heave and pitch needs the 2 x 2
stiffness K = [[C33 + dC33, C35 + dC35], [C53 + dC53, C55 - U^2 A33^0 + dC55]] to have K55 > 0
and det K > 0 (M^-1 K then has no negative eigenvalue: no static divergence).

A33^0 is the integral of the sectional heave added mass at the lowest computed frequency
(``omega_low``, default the case's lowest): the static limit; for deeply submerged pods it varies
little with frequency.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from striptheory.appendages.fins import fin_impedance

HEAVE, PITCH = 2, 4


def heave_pitch_stiffness(case, *, with_fins: bool = True, omega_low: float | None = None) -> dict:
    """Per speed of ``case``: the static heave-pitch stiffness at that speed (module doc).

    Returns a dict of arrays over the case's speeds: ``speed`` (m/s), ``C55``, ``munk``
    (-U^2 A33^0, N m), ``fins55`` (the fins' dC55), ``K`` (speed, 2, 2), ``K55``, ``det``, ``stable``
    (bool), and the scalar ``A33_0`` (kg) with the ``omega_low`` it was taken at.
    """
    from striptheory.workflow.solve import fins_from_case, solve

    omega = np.atleast_1d(np.asarray(case.omega, dtype=float))
    w0 = float(omega.min() if omega_low is None else omega_low)
    bare = dataclasses.replace(case, speeds=[0.0], wave_directions=[180.0], omega=[w0], fins=[])
    res = solve(bare)
    a33 = float(np.real(res.added_mass.isel(speed=0, wave_direction=0, omega=0).values[HEAVE, HEAVE]))
    C = np.asarray(res.restoring.values, dtype=float)
    speeds = np.atleast_1d(np.asarray(case.speeds, dtype=float))
    fins = fins_from_case(case) if with_fins else []
    K = np.zeros((len(speeds), 2, 2))
    fins55 = np.zeros(len(speeds))
    for s, u in enumerate(speeds):
        dC = np.zeros((6, 6))
        if fins and u > 0:
            # the fins' stiffness: the real part of their impedance as omega_e -> 0 (-omega_e^2 dA -> 0)
            dC = fin_impedance(fins, np.array([u]), np.array([180.0]), np.array([1e-6]), rho=case.rho, g=case.g)[0, 0, 0].real
        idx = [HEAVE, PITCH]
        K[s] = C[np.ix_(idx, idx)] + dC[np.ix_(idx, idx)]
        K[s, 1, 1] -= u**2 * a33
        fins55[s] = dC[PITCH, PITCH]
    det = np.linalg.det(K)
    return dict(speed=speeds, C55=np.full(len(speeds), C[PITCH, PITCH]), munk=-speeds**2 * a33, fins55=fins55,
                K=K, K55=K[:, 1, 1], det=det, stable=(K[:, 1, 1] > 0) & (det > 0), A33_0=a33, omega_low=w0)
