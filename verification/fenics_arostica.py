#!/usr/bin/python3
"""Independent reference for the Arostica et al. 2025 monoventricular benchmark (not part of
heartcal's build; needs python3-dolfin).

The same problem as samples/verification/arostica_step_{0A,0B,1}.yaml, on the same mesh and
cell fibres heart-phantom writes, in a locking-free element of FEniCS' own assembly:
Taylor-Hood P2-P1 (displacement, pressure) with the ST91 energy U(J) = K/4 (J^2 - 1 - 2 ln J)
in its mixed (Legendre) form p J - U*(p), which is exact, not the quadratic approximation;
Holzapfel-Ogden with I1 isochoric and the fibre terms in C (switch k = 100); Kelvin-Voigt
S_v = eta dE/dt; consistent mass; Robin springs and dashpots as surface integrals (epicardium
normal, base in all directions); the endocardial follower pressure and the fibre stress
S_a = tau f0 (x) f0 from the benchmark's ODEs (RK4 at 10 us); BDF2 in time (backward Euler on
the first step), as heartcal's --dynamic. SI inside. Prints time and the displacements of
p0 and p1 in mm (the CSV columns of heart-simulate --dynamic). The constants are the
benchmark's, stated here again rather than read from the problem files, so that a misread
key there shows up as a difference.

  gmsh -3 -setnumber h 5 samples/verification/arostica_ellipsoid.geo -o lv.msh
  heart-phantom --arostica-ellipsoid --gmsh lv.msh -o lv.vtu --surfaces lv_surfaces.vtp
  /usr/bin/python3 verification/fenics_arostica.py 0A lv.vtu lv_surfaces.vtp --dt 2e-3 \\
      --until 0.4 > fenics_0A.csv
"""
import argparse
import sys

import dolfin as df
import numpy as np

from fenics_land_mesh import newton_by_mumps, tet_mesh
from heartcal_vtu import read_arrays

args = argparse.ArgumentParser(description=__doc__.split("\n")[0])
args.add_argument("step", choices=["0A", "0B", "1"])
args.add_argument("mesh")
args.add_argument("surfaces")
args.add_argument("--dt", type=float, default=1e-3, help="time step, s")
args.add_argument("--until", type=float, default=1.0, help="end time, s")
args.add_argument("--output", type=float, default=1e-2,
                  help="output interval, s (every round(output / dt) steps)")
args.add_argument("--degree", type=int, default=4, help="quadrature degree")
args.add_argument("--normal", choices=["facet", "exact"], default="facet",
                  help="the epicardial springs' direction: the mesh's facet normal, or the "
                  "normal of the smooth ellipsoid r_s 35, r_l 97 mm at the point")
args = args.parse_args()


vol = read_arrays(args.mesh)
mesh = tet_mesh(vol["Points"].reshape(-1, 3) * 1e-3, vol["connectivity"].reshape(-1, 4))  # m
cells = mesh.num_cells()

# Facet tags from the surfaces file (its points carry the mesh's point ids).
surf = read_arrays(args.surfaces)
ids = surf["mesh_point_id"]
tri = ids[surf["connectivity"].reshape(-1, 3)]
if len(tri) != len(surf["tag"]):
    sys.exit(f"{args.surfaces}: {len(tri)} triangles, {len(surf['tag'])} tags")
tag_of = {tuple(sorted(t)): int(g) for t, g in zip(tri, surf["tag"])}
mesh.init(2, 0)
markers = df.MeshFunction("size_t", mesh, 2, 0)
found = 0
for f in df.facets(mesh):
    key = tuple(sorted(f.entities(0)))
    if key in tag_of:
        markers[f] = tag_of[key]
        found += 1
if found != len(tag_of):
    sys.exit(f"{args.surfaces}: {len(tag_of) - found} triangles are not faces of {args.mesh}")

# Cell fibre and the law's second family (heart-phantom's `sheet`, the benchmark's n0).
DG0 = df.VectorFunctionSpace(mesh, "DG", 0)
f0, n0 = df.Function(DG0), df.Function(DG0)
dofmap = np.array([DG0.dofmap().cell_dofs(c) for c in range(cells)])
for fn, name in ((f0, "fibre"), (n0, "sheet")):
    vals = np.empty(DG0.dim())
    vals[dofmap.reshape(-1)] = vol[name].reshape(-1, 3).reshape(-1)
    fn.vector().set_local(vals)
    fn.vector().apply("insert")
    for c in range(0, cells, max(1, cells // 7)):  # the cell order is the file's
        mid = df.Cell(mesh, c).midpoint()
        if np.abs(fn(mid) - vol[name].reshape(-1, 3)[c]).max() > 1e-12:
            sys.exit(f"{args.mesh}: {name} of cell {c} misplaced")

P2 = df.VectorElement("Lagrange", mesh.ufl_cell(), 2)
P1 = df.FiniteElement("Lagrange", mesh.ufl_cell(), 1)
W = df.FunctionSpace(mesh, df.MixedElement([P2, P1]))
w, w_n, w_nn = df.Function(W), df.Function(W), df.Function(W)
v_n, v_nn = df.Function(W), df.Function(W)  # velocities (only their u part is used)
u, p = df.split(w)
test = df.TestFunction(W)
du, _ = df.split(test)

dt = args.dt
c0, c1, c2 = df.Constant(1.0), df.Constant(-1.0), df.Constant(0.0)  # BE first, then BDF2


def rate(y, y_n, y_nn):
    return (c0 * y + c1 * y_n + c2 * y_nn) / dt


I = df.Identity(3)


def green(v):
    Fv = I + df.grad(v)
    return 0.5 * (Fv.T * Fv - I)


F = I + df.grad(u)
J = df.det(F)
C = F.T * F
u_n, u_nn = df.split(w_n)[0], df.split(w_nn)[0]
vel = rate(u, u_n, u_nn)
acc = rate(vel, df.split(v_n)[0], df.split(v_nn)[0])

a, b, af, bf, as_, bs, afs, bfs, k = 59.0, 8.023, 18472.0, 16.026, 2481.0, 11.12, 216.0, 11.436, 100.0
K, eta, rho = 1e6, 100.0, 1000.0
I1bar = J ** (-2.0 / 3.0) * df.tr(C)
I4f, I4n, I8 = df.inner(f0, C * f0), df.inner(n0, C * n0), df.inner(f0, C * n0)


def switched(ai, bi, I4):
    return ai / (2 * bi) / (1 + df.exp(-k * (I4 - 1))) * (df.exp(bi * (I4 - 1) ** 2) - 1)


psi = (a / (2 * b) * (df.exp(b * (I1bar - 3)) - 1) + switched(af, bf, I4f)
       + switched(as_, bs, I4n) + afs / (2 * bfs) * (df.exp(bfs * I8**2) - 1))
# U(J) = K/4 (J^2 - 1 - 2 ln J), U'(J) = K/2 (J - 1/J) = p at J_p = p/K + sqrt((p/K)^2 + 1);
# the mixed energy p J - U*(p), U*(p) = p J_p - U(J_p), is stationary in p exactly at J = J_p.
Jp = p / K + df.sqrt((p / K) ** 2 + 1)
Ustar = p * Jp - K / 4 * (Jp**2 - 1 - 2 * df.ln(Jp))
tau = df.Constant(0.0)
pressure = df.Constant(0.0)
md = {"quadrature_degree": args.degree}
dx = df.dx(metadata=md)
ds = df.Measure("ds", domain=mesh, subdomain_data=markers, metadata={"quadrature_degree": 4})
energy = (psi + p * J - Ustar + tau / 2 * (I4f - 1)) * dx
R = df.derivative(energy, w, test)
Edot = rate(green(u), green(u_n), green(u_nn))
R += df.inner(F * (eta * Edot), df.grad(du)) * dx
R += rho * df.inner(acc, du) * dx
N = df.FacetNormal(mesh)
if args.normal == "exact":
    X = df.SpatialCoordinate(mesh)
    grad_level = df.as_vector((X[0] / 97e-3**2, X[1] / 35e-3**2, X[2] / 35e-3**2))
    Ne = grad_level / df.sqrt(df.inner(grad_level, grad_level))
else:
    Ne = N
R += (1e8 * df.inner(u, Ne) + 5e3 * df.inner(vel, Ne)) * df.inner(du, Ne) * ds(3)
R += df.inner(1e5 * u + 5e3 * vel, du) * ds(4)
R += pressure * df.inner(J * df.inv(F).T * N, du) * ds(1)
Jac = df.derivative(R, w)
solver = df.NonlinearVariationalSolver(df.NonlinearVariationalProblem(R, w, [], Jac))
newton_by_mumps(solver.parameters["newton_solver"], rtol=1e-9, atol=1e-10, iterations=25)
df.set_log_level(df.LogLevel.WARNING)


def bestel(rhs, t_end, h=1e-5):
    """y(t) of y' = rhs(t, y), y(0) = 0, by RK4 at h, tabulated."""
    n = int(np.ceil(t_end / h)) + 1
    ys = np.zeros(n + 1)
    y = 0.0
    for i in range(n):
        t = i * h
        k1 = rhs(t, y)
        k2 = rhs(t + h / 2, y + h / 2 * k1)
        k3 = rhs(t + h / 2, y + h / 2 * k2)
        k4 = rhs(t + h, y + h * k3)
        y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        ys[i + 1] = y
    return lambda t: np.interp(t, h * np.arange(n + 1), ys)


def s_plus(x, g):
    return 0.5 * (1 + np.tanh(x / g))


def switch_rate(t, t_sys, t_dias, amax=5.0, amin=-30.0, g=5e-3):
    f = s_plus(t - t_sys, g) * (1 - s_plus(t - t_dias, g))
    return amax * f + amin * (1 - f)


def tau_rhs(t, y):
    c = switch_rate(t, 0.16, 0.484)
    return -abs(c) * y + 150e3 * max(c, 0.0)


def pressure_rhs(t, y):
    g = 1 - s_plus(t - 0.484, 5e-3)
    bb = switch_rate(t, 0.17, 0.484) + 5.0 * g + 1.0
    return -abs(bb) * y + 16e3 * max(bb, 0.0) + 7e3 * g


zero = lambda t: 0.0
tau_of = bestel(tau_rhs, args.until) if args.step in ("0A", "1") else zero
pressure_of = bestel(pressure_rhs, args.until) if args.step in ("0B", "1") else zero

probes = [df.Point(*(np.array(x) * 1e-3)) for x in ((25, 30, 0), (0, 30, 0))]
print("time,p0_ux,p0_uy,p0_uz,p1_ux,p1_uy,p1_uz", flush=True)


def report(t):
    uu = w.sub(0, deepcopy=True)
    vals = [c * 1e3 for q in probes for c in uu(q)]
    print(f"{t:.6g}," + ",".join(f"{x:.10g}" for x in vals), flush=True)


print(f"# {mesh.num_cells()} tets, {W.dim()} dofs, dt {dt} s", file=sys.stderr, flush=True)
report(0.0)
steps = int(round(args.until / dt))
every = int(round(args.output / dt))
newton_total = 0
for n in range(1, steps + 1):
    t = n * dt
    tau.assign(tau_of(t))
    pressure.assign(pressure_of(t))
    its, _ = solver.solve()
    newton_total += its
    # the velocity at t_n+1 by the same rate formula, for the next step's acceleration
    vel_vals = (float(c0) * w.vector() + float(c1) * w_n.vector() + float(c2) * w_nn.vector()) / dt
    v_nn.assign(v_n)
    v_n.vector()[:] = vel_vals
    w_nn.assign(w_n)
    w_n.assign(w)
    c0.assign(1.5)
    c1.assign(-2.0)
    c2.assign(0.5)
    if n % every == 0:
        report(t)
print(f"# {steps} steps, {newton_total} Newton iterations", file=sys.stderr, flush=True)
