#!/usr/bin/python3
"""Independent reference for Land et al. 2015 problem 3 (not part of heartcal's build).

Taylor-Hood P2-P1, exactly incompressible Guccione (C = 2 kPa, bf = 8, bt = 2, bfs = 4),
base fixed, follower pressure on the endocardium ramped to 15 kPa, then the active tension
T_a ramped to 60 kPa at that pressure (energy T_a/2 (f0.C f0 - 1), as land2015_p3*.yaml),
on the *same* mesh heart-phantom --land-ellipsoid writes. The fibre is heart-phantom's
analytic field (helix +90 deg endocardium to -90 deg epicardium, linear in the ellipsoidal
wall coordinate t), evaluated at every quadrature point (a quadrature space of the form's
degree). Units: mm, kPa. Prints the endocardial and epicardial apex z and the cavity volume
after the inflation and at the end.

  heart-phantom --land-ellipsoid --resolution 2 -o e.vtu --surfaces s.vtp
  /usr/bin/python3 verification/fenics_land2015_p3.py e.vtu

--coarsen K takes K times fewer load steps (40 + 20 by default); a step that fails is halved.
--snes uses PETSc's Newton with a backtracking line search. Needs python3-dolfin.
"""
import argparse

import dolfin as df
import numpy as np

from fenics_land_mesh import land_mesh, newton_by_mumps, taylor_hood

args = argparse.ArgumentParser(description=__doc__.split("\n")[0])
args.add_argument("mesh")
args.add_argument("--coarsen", type=int, default=1, help="divide the load steps by this")
args.add_argument("--degree", type=int, default=4, help="quadrature degree")
args.add_argument("--snes", action="store_true", help="Newton with a line search (PETSc SNES)")
args = args.parse_args()


def land_fibre(x, endo=90.0, epi=-90.0):
    """heart-phantom's problem-3 fibre at the points x (n x 3, mm): see
    lib/heart/phantom/benchmarks.h."""
    rho = np.hypot(x[:, 0], x[:, 1])
    phi = np.arctan2(x[:, 1], x[:, 0])
    lo, hi = np.full(len(x), -0.5), np.full(len(x), 1.5)
    for _ in range(100):  # (rho / r_s(t))^2 + (z / r_l(t))^2 = 1 decreases in t
        tm = 0.5 * (lo + hi)
        out = (rho / (7 + 3 * tm)) ** 2 + (x[:, 2] / (17 + 3 * tm)) ** 2 > 1
        lo, hi = np.where(out, tm, lo), np.where(out, hi, tm)
    t = np.clip(0.5 * (lo + hi), 0, 1)
    rs, rl = 7 + 3 * t, 17 + 3 * t
    s = np.arctan2(rho / rs, -x[:, 2] / rl)
    e_rho = np.stack([np.cos(phi), np.sin(phi), 0 * phi], 1)
    m = rs[:, None] * np.cos(s)[:, None] * e_rho
    m[:, 2] += rl * np.sin(s)
    m /= np.linalg.norm(m, axis=1)[:, None]
    c = np.stack([-np.sin(phi), np.cos(phi), 0 * phi], 1)
    a = np.radians(endo + t * (epi - endo))
    return np.cos(a)[:, None] * c + np.sin(a)[:, None] * m


mesh, markers = land_mesh(args.mesh)
md = {"quadrature_degree": args.degree, "quadrature_rule": "default"}
dx = df.Measure("dx", domain=mesh, metadata=md)
ds = df.Measure("ds", domain=mesh, subdomain_data=markers, metadata={"quadrature_degree": 4})

# The fibre at the quadrature points of dx.
Qe = df.VectorElement("Quadrature", mesh.ufl_cell(), args.degree, quad_scheme="default")
Q = df.FunctionSpace(mesh, Qe)
f0 = df.Function(Q)
X = Q.tabulate_dof_coordinates().reshape(-1, 3)[::3]  # one row per point (3 components each)
f0.vector().set_local(land_fibre(X).reshape(-1))
f0.vector().apply("insert")

W, w, u, p, v, bc = taylor_hood(mesh, markers)

I = df.Identity(3)
F = I + df.grad(u)
J = df.det(F)
C = F.T * F
E = 0.5 * (C - I)
# Q = bf E_ff^2 + bt (E_ss^2 + E_nn^2 + 2 E_sn^2) + 2 bfs (E_fs^2 + E_fn^2), frame-free:
# |E f|^2 = E_ff^2 + E_fs^2 + E_fn^2 and |E|^2 = E_ff^2 + 2 (E_fs^2 + E_fn^2) + (transverse).
bf, bt, bfs, C_mat = 8.0, 2.0, 4.0, 2.0  # kPa
Eff = df.inner(f0, E * f0)
Ef2 = df.inner(E * f0, E * f0)
Qg = bf * Eff**2 + bt * (df.inner(E, E) - 2 * Ef2 + Eff**2) + 2 * bfs * (Ef2 - Eff**2)
psi = C_mat / 2 * (df.exp(Qg) - 1)
Ta = df.Constant(0.0)
pressure = df.Constant(0.0)
N = df.FacetNormal(mesh)
Pi = (psi + Ta / 2 * (df.inner(f0, C * f0) - 1)) * dx - p * (J - 1) * dx
R = df.derivative(Pi, w, df.TestFunction(W))
R += pressure * df.inner(J * df.inv(F).T * N, v) * ds(1)  # follower pressure, as problem 2
Jac = df.derivative(R, w)
solver = df.NonlinearVariationalSolver(df.NonlinearVariationalProblem(R, w, bc, Jac))
if args.snes:  # PETSc's Newton with a backtracking line search
    solver.parameters["nonlinear_solver"] = "snes"
    prm = solver.parameters["snes_solver"]
    prm["line_search"] = "bt"
else:
    prm = solver.parameters["newton_solver"]
newton_by_mumps(prm)

endo = np.array([0.0, 0.0, -17.0])
epi = np.array([0.0, 0.0, -20.0])
# The cavity volume: 1/3 of the flux of x - x0 out of the cavity, x0 on the base plane
# z = 5 mm, where the fixed lid closing the ring then adds nothing; the wall's normal on the
# endocardium points into the cavity.
x = df.SpatialCoordinate(mesh) + u - df.Constant((0.0, 0.0, 5.0))


def report(label):
    uu = w.sub(0, deepcopy=True)
    vol = -df.assemble(df.inner(x, J * df.inv(F).T * N) * ds(1)) / 3
    print(f"{label}: endo apex z {endo[2] + uu(endo)[2]:.4f} mm, epi apex z "
          f"{epi[2] + uu(epi)[2]:.4f} mm, cavity {vol / 1000:.4f} mL ({mesh.num_cells()} tets)",
          flush=True)


def solve_to(c, old, new, depth=0):
    """Newton at c = new from the state at c = old; a failed step is halved (plain Newton
    diverges on some meshes where smaller steps pass)."""
    saved = w.vector().get_local()
    c.assign(new)
    try:
        solver.solve()
    except RuntimeError:
        if depth >= 6:
            raise
        w.vector().set_local(saved)
        w.vector().apply("insert")
        print(f"step to {new:.4g} failed: halved", flush=True)
        solve_to(c, old, 0.5 * (old + new), depth + 1)
        solve_to(c, 0.5 * (old + new), new, depth + 1)


def ramp(c, a, b, steps):
    vals = np.linspace(a, b, -(-steps // args.coarsen) + 1)
    for old, new in zip(vals[:-1], vals[1:]):
        solve_to(c, old, new)


report("rest")
ramp(pressure, 0, 15, 40)
report("15 kPa")
ramp(Ta, 0, 60, 20)
report("15 kPa, T_a 60 kPa")
