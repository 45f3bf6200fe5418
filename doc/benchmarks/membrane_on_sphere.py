#!/usr/bin/env python3
"""Axisymmetric reference solution for the sphere-plate benchmark (thesis 3.3.1).

A rigid sphere of radius Rs and weight F rests on a circular St. Venant-Kirchhoff membrane of
radius a, pinned at its rim, which carries its own weight q per reference area. The membrane
wraps the sphere (frictionless) up to a release angle psi_c and spans freely from there to the
rim. Bending of the plate is neglected (its bending length sqrt(D / T) is about 2 mm against a
span of 350 mm), and so is the deformation of the sphere: this gives the contact area that a
shell code must approach as the sphere is made stiff, and a reference for the deformable one.

Unknowns along the reference radius R (0 <= R <= a): deformed radius r, meridian angle phi,
first Piola-Kirchhoff membrane forces P1 (meridional) and P2 (hoop) per reference length, with
stretches l1 = ds/dR, l2 = r/R, Green strains E_i = (l_i^2 - 1)/2 and
S1 = C (E1 + nu E2), S2 = C (E2 + nu E1), C = E h / (1 - nu^2), P_i = l_i S_i.
Equilibrium of a ring: d(R P1 cos phi)/dR = P2 (radial), 2 pi R P1 sin phi = F + q pi R^2
(vertical, free span). In the contact zone r = Rs sin psi, phi = psi and the tangential
equation d(R P1)/dR = P2 cos psi + q R sin psi holds (frictionless); the contact zone ends
where the vertical force carried by the membrane reaches the weight of sphere and membrane.
Shooting on the pole stretch l0 makes the free span end at r(a) = a.

Usage: membrane_on_sphere.py [E_plate h_plate]   (defaults: the thesis' values)
"""
import sys

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

Rs, a = 0.125, 0.35
E = float(sys.argv[1]) if len(sys.argv) > 1 else 2.1e5
h = float(sys.argv[2]) if len(sys.argv) > 2 else 0.003
nu, rho_p, g = 0.3, 1.0, 980.665
F = 10.0 * 0.03 * g * 4.0 * np.pi * Rs**2  # sphere: rho = 10, h = 0.03
q = rho_p * h * g
C = E * h / (1.0 - nu**2)


def S(l1, l2):
    E1, E2 = 0.5 * (l1 * l1 - 1.0), 0.5 * (l2 * l2 - 1.0)
    return C * (E1 + nu * E2), C * (E2 + nu * E1)


def contact_rhs(R, y):
    psi, dpsi = y
    l1, l2 = Rs * dpsi, Rs * np.sin(psi) / R
    S1, S2 = S(l1, l2)
    P1, P2 = l1 * S1, l2 * S2
    dl2 = Rs * (np.cos(psi) * dpsi * R - np.sin(psi)) / R**2
    dP1_dl1, dP1_dl2 = S1 + C * l1 * l1, C * nu * l1 * l2
    # d(R P1)/dR = P1 + R (dP1_dl1 Rs psi'' + dP1_dl2 dl2) = P2 cos psi + q R sin psi
    d2psi = ((P2 * np.cos(psi) + q * R * np.sin(psi) - P1) / R - dP1_dl2 * dl2) / (dP1_dl1 * Rs)
    return [dpsi, d2psi]


def contact_zone(l0):
    """Integrate the wrapped zone from the pole; stop where the sphere's weight is carried."""
    eps = 1e-7
    y0 = [l0 * eps / Rs, l0 / Rs]

    def released(R, y):
        psi, dpsi = y
        l1, l2 = Rs * dpsi, Rs * np.sin(psi) / R
        P1 = l1 * S(l1, l2)[0]
        return 2.0 * np.pi * R * P1 * np.sin(psi) - (F + q * np.pi * R * R)

    released.terminal, released.direction = True, 1
    sol = solve_ivp(contact_rhs, (eps, a), y0, events=released, rtol=1e-10, atol=1e-12)
    if not sol.t_events[0].size:
        return None
    Rc = sol.t_events[0][0]
    psi, dpsi = sol.y_events[0][0]
    return Rc, psi, dpsi


def l1_from_P1(P1, l2):
    return brentq(lambda l1: l1 * S(l1, l2)[0] - P1, 1e-3, 50.0)


def free_span(Rc, psi, dpsi):
    l1, l2 = Rs * dpsi, Rs * np.sin(psi) / Rc
    P1 = l1 * S(l1, l2)[0]
    r0, H0, z0 = Rs * np.sin(psi), Rc * P1 * np.cos(psi), -Rs * np.cos(psi)

    def rhs(R, y):
        r, H, z = y
        V = (F + q * np.pi * R * R) / (2.0 * np.pi)
        P1 = np.hypot(H, V) / R
        l2 = r / R
        l1 = l1_from_P1(P1, l2)
        P2 = l2 * S(l1, l2)[1]
        c, s = H / np.hypot(H, V), V / np.hypot(H, V)
        return [l1 * c, P2, l1 * s]

    sol = solve_ivp(rhs, (Rc, a), [r0, H0, z0], rtol=1e-10, atol=1e-12)
    return sol.y[0, -1], sol.y[2, -1]


def mismatch(l0):
    cz = contact_zone(l0)
    if cz is None:
        return np.nan
    return free_span(*cz)[0] - a


# bracket the pole stretch: r(a) - a changes sign
ls = np.linspace(1.01, 3.0, 60)
ms = [mismatch(l) for l in ls]
root = None
for i in range(len(ls) - 1):
    if np.isfinite(ms[i]) and np.isfinite(ms[i + 1]) and ms[i] * ms[i + 1] < 0:
        root = brentq(mismatch, ls[i], ls[i + 1], xtol=1e-12)
        break
if root is None:
    sys.exit("membrane_on_sphere: no pole stretch between 1.01 and 3 closes the span")
Rc, psi, dpsi = contact_zone(root)
r_end, z_end = free_span(Rc, psi, dpsi)
area = 2.0 * np.pi * Rs**2 * (1.0 - np.cos(psi))
print(f"plate E = {E:g} Pa, h = {h:g} m; sphere weight {F:.3f} N, plate weight {q*np.pi*a*a:.3f} N")
print(f"pole stretch {root:.4f}, release radius (reference) {Rc:.4f} m, release angle "
      f"{np.degrees(psi):.2f} deg")
print(f"contact area on the sphere {area:.5f} m^2 (reference plate area in contact "
      f"{np.pi*Rc*Rc:.5f} m^2)")
print(f"depth of the sphere's bottom below the rim {z_end + Rs:.5f} m")
