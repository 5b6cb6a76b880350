#!/usr/bin/env python3
"""Checks of the sections, laminates, temperature and junctions (issue 24) against closed forms
computed here, from the case's numbers given on the command line (docs/VERIFICATION.md,
"Sections, laminates, temperature, junctions").

usage:
  check_sections.py clt DIR SECTION PLIES                 the section's A, B, D in summary.json
                                                           against classical lamination theory
  check_sections.py navier DIR SECTION PLIES q a b TOL    the center deflection of a simply
                                                           supported plate (Navier series)
  check_sections.py stepped DIR P L a E b t1 t2 TOL       the tip of a stepped cantilever
  check_sections.py bimetal DIR PLIES L TOL dT            the tip of a heated cantilever strip
  check_sections.py bimetal_arc DIR PLIES L TOL dT        the same on the nonlinear path: the
                                                           tip of its circular arc
  check_sections.py thermal_free DIR alpha dTg t TOL E    a free plate's curvature, no moment
  check_sections.py thermal_clamped DIR E nu alpha dTg t TOL [dT0]
                                                           a clamped plate's moment (and
                                                           membrane force, edge reactions)
  check_sections.py buckling DIR PLIES a b TOL            an orthotropic plate's buckling load
  check_sections.py ibeam DIR P L E nu h bf tf tw TOL_W TOL_S
                                                           an I-beam cantilever: tip deflection
                                                           (bending and the web's shear) within
                                                           TOL_W, the top flange's stress at the
                                                           probe "flange" within TOL_S

  check_sections.py t_joint DIR clamped|free P L E b t TOL  three strips at a junction: the
                                                           clamped joint holds them all; the
                                                           free joint turns as one
  check_sections.py value KIND ARGS...                   print the reference of check KIND
                                                           (navier, stepped, bimetal,
                                                           bimetal_arc, ibeam) for ARGS, the
                                                           check's without DIR and TOL

PLIES: "E1:E2:G12:nu12:t:angle_deg[:alpha1:alpha2]" per ply, bottom to top, separated by "/".
"""
import json
import math
import sys


def load(folder):
    with open(f"{folder}/summary.json") as f:
        s = json.load(f)
    if not s.get("converged"):
        sys.exit(f"{folder}: the run did not converge: {s.get('message')}")
    return s


def plies_of(spec):
    out = []
    for p in spec.split("/"):
        v = [float(x) for x in p.split(":")]
        out.append({"E1": v[0], "E2": v[1], "G12": v[2], "nu12": v[3], "t": v[4],
                    "angle": math.radians(v[5]), "a1": v[6] if len(v) > 6 else 0.0,
                    "a2": v[7] if len(v) > 7 else 0.0})
    return out


def qbar(p):
    """Jones, Mechanics of Composite Materials, eq. 2.85: the rotated reduced stiffness."""
    nu21 = p["nu12"] * p["E2"] / p["E1"]
    den = 1 - p["nu12"] * nu21
    Q11, Q22, Q12, Q66 = p["E1"] / den, p["E2"] / den, p["nu12"] * p["E2"] / den, p["G12"]
    c, s = math.cos(p["angle"]), math.sin(p["angle"])
    q11 = Q11 * c**4 + 2 * (Q12 + 2 * Q66) * s * s * c * c + Q22 * s**4
    q22 = Q11 * s**4 + 2 * (Q12 + 2 * Q66) * s * s * c * c + Q22 * c**4
    q12 = (Q11 + Q22 - 4 * Q66) * s * s * c * c + Q12 * (s**4 + c**4)
    q66 = (Q11 + Q22 - 2 * Q12 - 2 * Q66) * s * s * c * c + Q66 * (s**4 + c**4)
    q16 = (Q11 - Q12 - 2 * Q66) * s * c**3 + (Q12 - Q22 + 2 * Q66) * s**3 * c
    q26 = (Q11 - Q12 - 2 * Q66) * s**3 * c + (Q12 - Q22 + 2 * Q66) * s * c**3
    return [[q11, q12, q16], [q12, q22, q26], [q16, q26, q66]]


def abd(plies):
    t = sum(p["t"] for p in plies)
    A = [[0.0] * 3 for _ in range(3)]
    B = [[0.0] * 3 for _ in range(3)]
    D = [[0.0] * 3 for _ in range(3)]
    z0 = -t / 2
    for p in plies:
        z1 = z0 + p["t"]
        Q = qbar(p)
        for i in range(3):
            for j in range(3):
                A[i][j] += Q[i][j] * (z1 - z0)
                B[i][j] += Q[i][j] * (z1 * z1 - z0 * z0) / 2
                D[i][j] += Q[i][j] * (z1**3 - z0**3) / 3
        z0 = z1
    return A, B, D, t


def probe(s, name, comp):
    return s["steps"][-1]["probes"][name]["displacement"][comp]


def report(label, computed, ref, tol):
    err = (computed - ref) / abs(ref)
    print(f"{label}: computed {computed:.8g}, reference {ref:.8g}, relative error {err:+.3e} "
          f"(tolerance {tol:g})")
    if not math.isfinite(err) or abs(err) > tol:
        sys.exit(f"{label}: relative error {err:+.3e} exceeds {tol:g}")


def check_clt(folder, section, spec):
    s = load(folder)
    sec = s["sections"][section]
    A, B, D, _ = abd(plies_of(spec))
    scale = {"A": max(abs(x) for r in A for x in r), "B": max(abs(x) for r in A for x in r) *
             sum(p["t"] for p in plies_of(spec)), "D": max(abs(x) for r in D for x in r)}
    for key, ref in (("A", A), ("B", B), ("D", D)):
        for i in range(3):
            for j in range(3):
                if abs(sec[key][i][j] - ref[i][j]) > 1e-12 * scale[key]:
                    sys.exit(f"{folder}: section {section} {key}[{i}][{j}] = {sec[key][i][j]!r}, "
                             f"classical lamination theory {ref[i][j]!r}")
    print(f"{folder}: section {section}'s A, B, D agree with classical lamination theory")


def navier(D, q, a, b, x, y, terms=399):
    """Navier's double sine series of a simply supported orthotropic plate (D16 = D26 = 0)."""
    D11, D12, D22, D66 = D[0][0], D[0][1], D[1][1], D[2][2]
    w = 0.0
    for m in range(1, terms + 1, 2):
        for n in range(1, terms + 1, 2):
            den = m * n * (D11 * (m / a)**4 + 2 * (D12 + 2 * D66) * (m * n / (a * b))**2 +
                           D22 * (n / b)**4)
            w += math.sin(m * math.pi * x / a) * math.sin(n * math.pi * y / b) / den
    return 16 * q / math.pi**6 * w


def strip_clt(plies, dT):
    """A strip of plies (nu = 0: a beam) under a uniform temperature change dT: the membrane
    strain e0 and curvature k that lamination theory gives it, free, [A B; B D]^-1 [N_T; M_T]
    along x."""
    t = sum(p["t"] for p in plies)
    z0 = -t / 2
    A = B = D = NT = MT = 0.0
    for p in plies:
        z1 = z0 + p["t"]
        A += p["E1"] * (z1 - z0)
        B += p["E1"] * (z1 * z1 - z0 * z0) / 2
        D += p["E1"] * (z1**3 - z0**3) / 3
        NT += p["E1"] * p["a1"] * dT * (z1 - z0)
        MT += p["E1"] * p["a1"] * dT * (z1 * z1 - z0 * z0) / 2
        z0 = z1
    k = (A * MT - B * NT) / (A * D - B * B)
    e0 = (D * NT - B * MT) / (A * D - B * B)
    # Timoshenko (1925) for two layers, m = t1/t2, n = E1/E2: the same curvature.
    if len(plies) == 2:
        p1, p2 = plies
        m, n, h = p1["t"] / p2["t"], p1["E1"] / p2["E1"], t
        kt = 6 * (p2["a1"] - p1["a1"]) * dT * (1 + m)**2 / (
            h * (3 * (1 + m)**2 + (1 + m * n) * (m * m + 1 / (m * n))))
        if abs(kt - k) > 1e-10 * abs(k):
            sys.exit(f"bimetal: lamination theory's curvature {k!r} differs from "
                     f"Timoshenko's {kt!r}")
    return e0, k


def arc_tip(e0, k, L):
    """Finite rotations: the energy's Green strain e0 and change of the second fundamental form
    k (rest coordinates) take the lamination values, so the strip is a circular arc of stretch
    s = sqrt(1 + 2 e0) and curvature kappa = k / s^2 per deformed length, turning by theta =
    k L / s; its tip moves by L - sin(theta) / kappa along the strip (shortening) and
    (1 - cos(theta)) / kappa across it (rise). Returns (shortening, rise, theta)."""
    st = math.sqrt(1 + 2 * e0)
    kappa, theta = k / st**2, k * L / st
    return L - math.sin(theta) / kappa, (1 - math.cos(theta)) / abs(kappa), theta


def stepped_tip(P, L, x0, E, b, t1, t2):
    """Beam theory: the tip deflection of a cantilever of thickness t1 up to x0, t2 beyond."""
    I1, I2 = b * t1**3 / 12, b * t2**3 / 12
    return P / (3 * E) * ((L**3 - (L - x0)**3) / I1 + (L - x0)**3 / I2)


def ibeam_tip(P, L, E, nu, h, bf, tf, tw):
    """An I-beam cantilever (flange width bf and thickness tf, web tw, h between the flanges'
    mid-surfaces): the tip deflection of bending and of the web's shear, and I."""
    I = tw * h**3 / 12 + 2 * (bf * tf**3 / 12 + bf * tf * (h / 2)**2)
    G = E / (2 * (1 + nu))
    return P * L**3 / (3 * E * I), P * L / (G * tw * h), I


def navier_center(spec, q, la, lb):
    _, _, D, _ = abd(plies_of(spec))
    if abs(D[0][2]) > 1e-12 * D[0][0] or abs(D[1][2]) > 1e-12 * D[0][0]:
        sys.exit("navier: the series needs D16 = D26 = 0")
    return navier(D, q, la, lb, la / 2, lb / 2)


def value(kind, a):
    """The reference of a check, printed for tools/verify.sh's studies (no run needed)."""
    if kind == "navier":
        return navier_center(a[0], *(float(x) for x in a[1:4]))
    if kind == "stepped":
        return stepped_tip(*(float(x) for x in a))
    if kind == "bimetal":
        e0, k = strip_clt(plies_of(a[0]), float(a[2]))
        return abs(k) * float(a[1])**2 / 2
    if kind == "bimetal_arc":
        e0, k = strip_clt(plies_of(a[0]), float(a[2]))
        return arc_tip(e0, k, float(a[1]))[1]
    if kind == "ibeam":
        wb, ws, _ = ibeam_tip(*(float(x) for x in a))
        return wb + ws
    sys.exit(f"value: unknown kind '{kind}' (navier, stepped, bimetal, bimetal_arc, ibeam)")


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    mode, folder, a = sys.argv[1], sys.argv[2], sys.argv[3:]
    if mode == "value":
        print(f"{value(folder, a):.10g}")
        return
    if mode == "clt":
        check_clt(folder, a[0], a[1])
    elif mode == "navier":
        section, spec = a[0], a[1]
        q, la, lb, tol = (float(x) for x in a[2:6])
        check_clt(folder, section, spec)
        report(f"{folder}: center deflection", abs(probe(load(folder), "center", 2)),
               navier_center(spec, q, la, lb), tol)
    elif mode == "stepped":
        *args, tol = (float(v) for v in a)
        report(f"{folder}: tip deflection", abs(probe(load(folder), "tip", 2)),
               stepped_tip(*args), tol)
    elif mode == "bimetal":
        # The tip of a cantilever strip of length L rises by k L^2 / 2.
        plies, L, tol, dT = plies_of(a[0]), float(a[1]), float(a[2]), float(a[3])
        _, k = strip_clt(plies, dT)
        report(f"{folder}: tip rise (curvature {k:.6g})", abs(probe(load(folder), "tip", 2)),
               abs(k) * L * L / 2, tol)
    elif mode == "bimetal_arc":
        plies, L, tol, dT = plies_of(a[0]), float(a[1]), float(a[2]), float(a[3])
        e0, k = strip_clt(plies, dT)
        shortening, rise, theta = arc_tip(e0, k, L)
        s = load(folder)
        d = [probe(s, "tip", c) for c in range(3)]
        print(f"{folder}: strain {e0:.6g}, curvature {k:.6g}, tip rotation {theta:.6g} rad")
        report(f"{folder}: tip shortening", -d[0], shortening, tol)
        report(f"{folder}: tip rise", abs(d[2]), rise, tol)
    elif mode == "thermal_free":
        alpha, dTg, t, tol = (float(v) for v in a[:4])
        s = load(folder)
        cells = s["steps"][-1]["probes"]["center"]
        K = cells["curvature_change"]
        report(f"{folder}: curvature K11", abs(K[0][0]), alpha * dTg / t, tol)
        report(f"{folder}: curvature K22", abs(K[1][1]), alpha * dTg / t, tol)
        # No stress: the moment a clamp would carry, E alpha dTg t^2 / (12 (1 - nu)), vanishes
        # (to 1e-6 of it, nu = 0.3 taken for the scale).
        E = float(a[4]) if len(a) > 4 else 1.0
        M = cells["moment"]
        big = max(abs(x) for r in M for x in r)
        scale = E * alpha * dTg * t * t / (12 * 0.7)
        print(f"{folder}: largest moment {big:.3e}, against {scale:.3e} held")
        if big > 1e-6 * scale:
            sys.exit(f"{folder}: a free plate under a linear temperature change carries a moment")
    elif mode == "thermal_clamped":
        # A held plate (the unit square, clamped on left, right, bottom, top) under dT0 and dTg:
        # N = -E alpha t dT0 / (1 - nu), M = -E alpha dTg t^2 / (12 (1 - nu)); the supports push
        # each edge inward with N_T per unit length.
        E, nu, alpha, dTg, t, tol = (float(v) for v in a[:6])
        dT0 = float(a[6]) if len(a) > 6 else 0.0
        s = load(folder)
        st = s["steps"][-1]
        M = st["probes"]["center"]["moment"]
        ref = E * alpha * dTg * t * t / (12 * (1 - nu))
        report(f"{folder}: moment M11", -M[0][0], ref, tol)
        report(f"{folder}: moment M22", -M[1][1], ref, tol)
        if dT0:
            NT = E * alpha * t * dT0 / (1 - nu)
            N = st["probes"]["center"]["membrane_force"]
            report(f"{folder}: membrane force N11", -N[0][0], NT, tol)
            report(f"{folder}: membrane force N22", -N[1][1], NT, tol)
            R = st["reactions"]
            for g, c, sign in (("left", 0, 1), ("right", 0, -1), ("bottom", 1, 1), ("top", 1, -1)):
                report(f"{folder}: reaction of {g}", sign * R[g]["force"][c], NT, tol)
    elif mode == "buckling":
        plies, la, lb, tol = plies_of(a[0]), float(a[1]), float(a[2]), float(a[3])
        _, _, D, _ = abd(plies)
        D11, D12, D22, D66 = D[0][0], D[0][1], D[1][1], D[2][2]
        ncr = min((math.pi / lb)**2 * (D11 * (m * lb / la)**2 + 2 * (D12 + 2 * D66) +
                                        D22 * (la / (m * lb))**2) for m in range(1, 20))
        s = load(folder)
        lam = s["buckling"]["load_factors"][0]
        report(f"{folder}: first buckling load factor", lam, ncr, tol)
    elif mode == "t_joint":
        # Three strips of length L meeting at a junction (t_joint.geo), P on the right strip's
        # far edge (nu = 0: beams, EI = E b t^3 / 12). "clamped": the joint clamped; the right
        # strip a cantilever, P L^3 / (3 EI), the others still. "free": the stem's far edge
        # clamped; the stem turns the joint by P L^2 / EI, the right tip falls by
        # (4/3) P L^3 / EI, the left strip turns with the joint, its tip rising by P L^3 / EI,
        # and the stem's tip moves by P L^3 / (2 EI) along x.
        kind = a[0]
        P, L, E, b, t, tol = (float(v) for v in a[1:])
        EI = E * b * t**3 / 12
        s = load(folder)
        d = {k: v["displacement"] for k, v in s["steps"][-1]["probes"].items()}
        if kind == "clamped":
            report(f"{folder}: loaded tip", -d["tip"][2], P * L**3 / (3 * EI), tol)
            still = max(abs(x) for k in ("left", "stem") for x in d[k])
            print(f"{folder}: largest displacement of the other strips' tips {still:.3e}")
            if still > 1e-10 * abs(d["tip"][2]):
                sys.exit(f"{folder}: the clamped joint lets the unloaded strips move")
        else:
            report(f"{folder}: loaded tip", -d["tip"][2], 4 * P * L**3 / (3 * EI), tol)
            report(f"{folder}: left tip (turning with the joint)", d["left"][2], P * L**3 / EI,
                   tol)
            report(f"{folder}: joint's sway", d["tip"][0], P * L**3 / (2 * EI), tol)
    elif mode == "ibeam":
        P, L, E, nu, h, bf, tf, tw, tol, tol_s = (float(v) for v in a)
        wb, ws, I = ibeam_tip(P, L, E, nu, h, bf, tf, tw)
        s = load(folder)
        report(f"{folder}: tip deflection (bending {wb:.6g}, shear {ws:.6g})",
               abs(probe(s, "tip", 2)), wb + ws, tol)
        st = s["steps"][-1]["probes"]["flange"]
        x = st["point"][0]
        N = st["membrane_force"][0][0]
        report(f"{folder}: top flange stress at x = {x:g}", abs(N / tf),
               P * (L - x) * (h / 2) / I, tol_s)
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
