# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Local-inclination (panel) model: the reference geometry, its control surfaces and their loads.

The geometry is a set of flat panels in body FRD axes with the origin at the c.g.; every panel
carries a uniform pressure and shear from the bridged local coefficients of
:mod:`.rarefied`, acting at its centroid. It is *not* the paper's vehicle (its Fig. 1 gives only
the main dimensions): it is a documented stand-in with the right size, used for what Table 1 does
not give, namely the variation of the coefficients with Knudsen and Mach number, the continuation
beyond the table, and the control surfaces (DESIGN.md 4.6-4.7).

Reference body ("flat-bottomed wedge lifting body"), stations xi measured aft from the nose,
default dimensions of ``config/vehicles/reference_spacecraft.yaml`` in brackets:

- planform: a trapezoid of length L, width ``w_n = 2 S / L - b`` at the nose and b at the base,
  so that its area is the reference area S (26.62 m^2 for L = 8.62 m, b = 4.23 m: w_n = 1.946 m);
- flat bottom (outward normal +z), the c.g. ``h_cg`` above it [0.4 m] and ``x_cg`` aft of the
  nose [5.45 m = 0.63 L: the panel model's aerodynamic centre at alpha = 10-45 deg, so that it
  is nearly neutral in pitch like Table 1 and its Kn/M variation of C_my stays small];
- roof: a centre ridge rising from ``h_nose`` [0.35 m] above the bottom at the nose to
  ``h_base`` [1.6 m] at the base; each roof half is two plane triangles (chine-ridge-ridge and
  chine-ridge-chine), facing up, outboard and slightly forward;
- a blunt triangular nose face (normal +x, 0.34 m^2: C_X of -0.05 at alpha = 0 like Table 1)
  and a triangular base (normal -x); the closed body has zero vector area;
- a vertical fin on the ridge at the base (two-faced rectangle [2 m^2], height = rudder height,
  trailing edge at the base).

Control surfaces: thin two-faced flat plates hinged at the base (xi = L) and extending aft of
it, each an area fraction of S and a chord from the configuration (span = area / chord)
[8% of S = 2.13 m^2 for the elevator, the aileron pair and the rudder, chord 1.05 m]:

- elevator: hinge line along y at the bottom of the base, centred (span 2.03 m), hinge
  mid-point (-3.17, 0, 0.40) m from the c.g.;
- ailerons: the same hinge line, one at each outboard end of the base (span 1.01 m each),
  hinge mid-points (-3.17, +-1.61, 0.40) m;
- rudder: hinge line along z at the fin trailing edge, from the ridge up (height 2.03 m),
  hinge mid-point (-3.17, 0, -2.21) m.

Each plate's force acts at its centroid, half a chord aft of the hinge line along the deflected
chord (about 0.5 m behind the hinge).

Deflection kinematics and signs (Stevens & Lewis, *Aircraft Control and Simulation*, Sec. 2.3):
positive elevator and aileron deflections move the trailing edge **down** (+z); the right aileron
takes +delta_a and the left -delta_a; positive rudder moves the trailing edge **left** (-y).
Deflecting rotates the plate about its hinge line: the chord direction becomes
``(-cos d, 0, sin d)`` (elevator, ailerons) or ``(-cos d, -sin d, 0)`` (rudder), so the local
incidence of the lower face of the elevator is ``alpha + delta_e`` at zero sideslip.
"""

from __future__ import annotations

import dataclasses
from typing import Any, NamedTuple

import numpy as np

from . import rarefied
from ...numerics.ops import Ops

__all__ = ['FlowCondition', 'Panel', 'ReferenceGeometry', 'SurfaceGeometry',
           'build_reference_geometry', 'panel_loads', 'polygon_panel', 'wind_direction_B']


@dataclasses.dataclass(frozen=True)
class Panel:
    """
    One flat panel of the local-inclination model.

    Attributes
    ----------
    name
        Label (``bottom``, ``roof_right``, ``elevator``, ...).
    area_m2
        Area of one face [m^2].
    normal_B
        Outward unit normal, body FRD components (floats or CasADi expressions).
    centroid_B
        Centroid relative to the c.g., body FRD components [m].
    two_sided
        True for a thin plate wetted on both faces (fin, control surfaces): the second face has
        normal ``-normal_B`` at the same centroid.

    """

    name: str
    area_m2: float
    normal_B: tuple[Any, Any, Any]
    centroid_B: tuple[Any, Any, Any]
    two_sided: bool = False


def polygon_panel(name: str, vertices_B: Any, two_sided: bool = False) -> Panel:
    """
    Flat panel from the vertices of a plane polygon (normal by the right-hand rule).

    Parameters
    ----------
    name
        Label of the panel.
    vertices_B
        (n, 3) array of vertices relative to the c.g., body FRD [m].
    two_sided
        Wetted on both faces.

    Raises
    ------
    ValueError
        If the polygon is degenerate (zero area) or not plane.

    """
    v = np.asarray(vertices_B, dtype=float)
    # Vector area (Newell's formula) and area-weighted centroid of a fan of triangles.
    vector_area = 0.5 * np.sum([np.cross(v[i], v[(i + 1) % len(v)]) for i in range(len(v))],
                               axis=0)
    area = float(np.linalg.norm(vector_area))
    if area <= 0.0:
        raise ValueError(f'panel {name}: degenerate polygon')
    normal = vector_area / area
    if np.max(np.abs((v - v[0]) @ normal)) > 1e-9 * max(1.0, float(np.max(np.abs(v)))):
        raise ValueError(f'panel {name}: vertices are not in one plane')
    weights, centres = [], []
    for i in range(1, len(v) - 1):
        weights.append(0.5 * float(np.linalg.norm(np.cross(v[i] - v[0], v[i + 1] - v[0]))))
        centres.append((v[0] + v[i] + v[i + 1]) / 3.0)
    centroid = np.average(np.array(centres), axis=0, weights=np.array(weights))
    return Panel(name, area, _triple(normal), _triple(centroid), two_sided)


def _triple(values: Any) -> tuple[float, float, float]:
    """Return three floats from a 3-vector."""
    x, y, z = (float(v) for v in values)
    return x, y, z


@dataclasses.dataclass(frozen=True)
class SurfaceGeometry:
    """
    A hinged control surface: thin rectangular plate rotating about its hinge line.

    Attributes
    ----------
    name
        ``elevator``, ``aileron_right``, ``aileron_left`` or ``rudder``.
    hinge_mid_B
        Middle of the hinge line relative to the c.g., body FRD [m].
    hinge_axis
        ``'y'`` (elevator, ailerons) or ``'z'`` (rudder).
    chord_m, span_m
        Chord (hinge to trailing edge) and span (along the hinge) [m].
    sign
        +1, or -1 for the left aileron (it deflects by -delta_a).

    """

    name: str
    hinge_mid_B: tuple[float, float, float]
    hinge_axis: str
    chord_m: float
    span_m: float
    sign: float = 1.0

    @property
    def area_m2(self) -> float:
        """Area of one face [m^2]."""
        return self.chord_m * self.span_m

    def panel(self, xp: Ops, deflection_rad: Any) -> Panel:
        """
        Return the plate at a deflection (trailing edge down, or left for the rudder, if > 0).

        The returned normal is the lower face (horizontal surfaces) or the right face (rudder).
        """
        d = self.sign * deflection_rad
        c, s = xp.cos(d), xp.sin(d)
        if self.hinge_axis == 'y':
            chord_dir = (-c, 0.0, s)
            normal = (s, 0.0, c)
        else:
            chord_dir = (-c, -s, 0.0)
            normal = (-s, c, 0.0)
        half = 0.5 * self.chord_m
        h = self.hinge_mid_B
        centroid = (h[0] + half * chord_dir[0], h[1] + half * chord_dir[1],
                    h[2] + half * chord_dir[2])
        return Panel(self.name, self.area_m2, normal, centroid, two_sided=True)


@dataclasses.dataclass(frozen=True)
class ReferenceGeometry:
    """The fixed panels of the reference body and its hinged control surfaces."""

    body: tuple[Panel, ...]
    elevator: SurfaceGeometry
    aileron_right: SurfaceGeometry
    aileron_left: SurfaceGeometry
    rudder: SurfaceGeometry

    def panels(self, xp: Ops, elevator_rad: Any = 0.0, aileron_rad: Any = 0.0,
               rudder_rad: Any = 0.0) -> list[Panel]:
        """All panels, control surfaces at the given deflections [rad]."""
        return [*self.body, self.elevator.panel(xp, elevator_rad),
                self.aileron_right.panel(xp, aileron_rad),
                self.aileron_left.panel(xp, aileron_rad), self.rudder.panel(xp, rudder_rad)]

    def describe(self) -> dict[str, Any]:
        """Areas [m^2], normals and centroids / hinge mid-points [m] as plain numbers."""
        out: dict[str, Any] = {}
        for p in self.body:
            out[p.name] = {'area_m2': p.area_m2, 'normal_B': list(p.normal_B),
                           'centroid_B_m': list(p.centroid_B), 'two_sided': p.two_sided}
        for g in (self.elevator, self.aileron_right, self.aileron_left, self.rudder):
            out[g.name] = {'area_m2': g.area_m2, 'hinge_mid_B_m': list(g.hinge_mid_B),
                           'hinge_axis': g.hinge_axis, 'chord_m': g.chord_m,
                           'span_m': g.span_m}
        return out


def build_reference_geometry(*, length_m: float, span_m: float, area_m2: float,
                             nose_height_m: float, base_height_m: float,
                             cg_from_nose_m: float, cg_above_bottom_m: float,
                             fin_area_m2: float, elevator: tuple[float, float],
                             aileron: tuple[float, float],
                             rudder: tuple[float, float]) -> ReferenceGeometry:
    """
    Build the reference lifting body described in the module docstring.

    Parameters
    ----------
    length_m, span_m, area_m2
        Overall length L, base width b and planform (reference) area S.
    nose_height_m, base_height_m
        Height of the roof ridge above the flat bottom at the nose and at the base [m].
    cg_from_nose_m, cg_above_bottom_m
        Station of the c.g. aft of the nose and its height above the flat bottom [m].
    fin_area_m2
        Area of one face of the fixed fin [m^2].
    elevator, aileron, rudder
        (area of one surface [m^2], chord [m]) of the elevator, of each aileron, of the rudder.

    Raises
    ------
    ValueError
        If the dimensions do not make a trapezoidal planform or the surfaces overlap.

    """
    L, b, S = length_m, span_m, area_m2
    w_nose = 2.0 * S / L - b
    if not 0.0 <= w_nose <= b:
        raise ValueError(f'reference area {S} m^2 needs L b / 2 <= S <= L b '
                         f'(L = {L} m, b = {b} m)')

    def point(xi: float, y: float, height: float) -> tuple[float, float, float]:
        """Body FRD point from station aft of nose, y, height above the bottom."""
        return cg_from_nose_m - xi, y, cg_above_bottom_m - height

    nose_l, nose_r = point(0.0, -w_nose / 2, 0.0), point(0.0, w_nose / 2, 0.0)
    base_l, base_r = point(L, -b / 2, 0.0), point(L, b / 2, 0.0)
    ridge_n, ridge_b = point(0.0, 0.0, nose_height_m), point(L, 0.0, base_height_m)
    interior = np.array(point(0.5 * L, 0.0, 0.25 * min(nose_height_m, base_height_m)))
    polygons = {
        'bottom': [nose_l, nose_r, base_r, base_l],
        'roof_right_front': [nose_r, ridge_n, ridge_b],
        'roof_right_rear': [nose_r, ridge_b, base_r],
        'roof_left_front': [nose_l, ridge_n, ridge_b],
        'roof_left_rear': [nose_l, ridge_b, base_l],
        'base': [base_l, base_r, ridge_b],
    }
    if w_nose > 0.0:
        polygons['nose'] = [nose_l, nose_r, ridge_n]
    body = [_outward(polygon_panel(name, v), interior) for name, v in polygons.items()]

    rudder_area, rudder_chord = rudder
    rudder_height = rudder_area / rudder_chord
    fin_chord = fin_area_m2 / rudder_height
    top = base_height_m
    fin = polygon_panel('fin', [point(L - fin_chord, 0.0, top), point(L, 0.0, top),
                                point(L, 0.0, top + rudder_height),
                                point(L - fin_chord, 0.0, top + rudder_height)], two_sided=True)
    body.append(_outward(fin, np.array(fin.centroid_B) - np.array([0.0, 1.0, 0.0])))

    e_area, e_chord = elevator
    a_area, a_chord = aileron
    e_span, a_span = e_area / e_chord, a_area / a_chord
    if e_span / 2 > b / 2 - a_span + 1e-9:
        raise ValueError(f'elevator span {e_span:.3f} m and aileron span {a_span:.3f} m do not '
                         f'fit on the base width {b} m')
    return ReferenceGeometry(
        tuple(body),
        elevator=SurfaceGeometry('elevator', point(L, 0.0, 0.0), 'y', e_chord, e_span),
        aileron_right=SurfaceGeometry('aileron_right', point(L, b / 2 - a_span / 2, 0.0), 'y',
                                      a_chord, a_span),
        aileron_left=SurfaceGeometry('aileron_left', point(L, a_span / 2 - b / 2, 0.0), 'y',
                                     a_chord, a_span, sign=-1.0),
        rudder=SurfaceGeometry('rudder', point(L, 0.0, top + rudder_height / 2), 'z',
                               rudder_chord, rudder_height))


def _outward(panel: Panel, interior_B: Any) -> Panel:
    """Flip the normal of a panel so that it points away from an interior point."""
    offset = np.asarray(panel.centroid_B) - np.asarray(interior_B)
    if float(np.dot(panel.normal_B, offset)) >= 0.0:
        return panel
    return dataclasses.replace(panel, normal_B=_triple(-np.asarray(panel.normal_B)))


class FlowCondition(NamedTuple):
    """
    Free-stream and surface parameters of the local coefficients (floats or symbols).

    Attributes
    ----------
    speed_ratio
        s = M sqrt(gamma / 2) [1].
    wall_to_freestream_temperature
        T_w / T_inf [1].
    cp_max
        Stagnation pressure coefficient of modified Newtonian theory [1].
    continuum_weight
        exp(-Kn / sqrt(2)) [1].
    sigma_n, sigma_t
        Normal and tangential momentum accommodation coefficients [1].
    skin_friction
        Continuum skin-friction coefficient (shear / q over cos eta) [1].

    """

    speed_ratio: Any
    wall_to_freestream_temperature: Any
    cp_max: Any
    continuum_weight: Any
    sigma_n: Any
    sigma_t: Any
    skin_friction: Any


def panel_loads(xp: Ops, panels: list[Panel], v_hat_B: tuple[Any, Any, Any],
                flow: FlowCondition) -> tuple[list[Any], list[Any]]:
    """
    Aerodynamic force and moment about the c.g. of a set of panels, per unit dynamic pressure.

    Parameters
    ----------
    xp
        Math namespace (:data:`~..ops.NP` or :data:`~..ops.CA`).
    panels
        Panels (a two-sided panel counts both faces).
    v_hat_B
        Unit vector of the vehicle's velocity relative to the air, body FRD.
    flow
        Bridged-coefficient parameters.

    Returns
    -------
    tuple
        (force_B [m^2], moment_B [m^3]): multiply by q to get N and N m.

    """
    w = flow.continuum_weight
    force = [0.0, 0.0, 0.0]
    moment = [0.0, 0.0, 0.0]
    for panel in panels:
        for face in ((1.0, -1.0) if panel.two_sided else (1.0,)):
            n = [face * c for c in panel.normal_B]
            sin_eta = n[0] * v_hat_B[0] + n[1] * v_hat_B[1] + n[2] * v_hat_B[2]
            cp_fm = rarefied.fm_pressure_from_sin(sin_eta, flow.speed_ratio,
                                                  flow.wall_to_freestream_temperature,
                                                  flow.sigma_n)
            cp_c = rarefied.continuum_pressure_from_sin(sin_eta, flow.cp_max)
            ct_fm = rarefied.fm_shear_per_cos(sin_eta, flow.speed_ratio, flow.sigma_t)
            cp = w * cp_c + (1.0 - w) * cp_fm
            ct = w * flow.skin_friction + (1.0 - w) * ct_fm
            # Pressure along the inward normal, shear along (sin(eta) n - v_hat).
            f = [panel.area_m2 * ((ct * sin_eta - cp) * n[i] - ct * v_hat_B[i])
                 for i in range(3)]
            r = panel.centroid_B
            m = (r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2],
                 r[0] * f[1] - r[1] * f[0])
            for i in range(3):
                force[i] = force[i] + f[i]
                moment[i] = moment[i] + m[i]
    return force, moment


def wind_direction_B(xp: Ops, alpha_rad: Any, beta_rad: Any) -> tuple[Any, Any, Any]:
    """Return the unit air-relative velocity in body FRD, (cos a cos b, sin b, sin a cos b)."""
    cb = xp.cos(beta_rad)
    return (xp.cos(alpha_rad) * cb, xp.sin(beta_rad), xp.sin(alpha_rad) * cb)
