"""What the FEniCS reference scripts share (needs python3-dolfin): a dolfin mesh of heartcal's
points and tetrahedra, the Land 2015 ellipsoid of a heartcal .vtu with facet markers (4 the
base plane z = 5 mm, 1 the endocardium: boundary facets whose midpoint lies inside the
mid-wall ellipsoid r_s = 8.5, r_l = 18.5 mm) and the Taylor-Hood space the Land scripts solve
in (units: mm), and the Newton settings."""
import dolfin as df
import numpy as np

from heartcal_vtu import read_vtu


def tet_mesh(points, cells):
    """A dolfin mesh of the points and tetrahedra, cell i the file's cell i."""
    mesh = df.Mesh()
    ed = df.MeshEditor()
    ed.open(mesh, "tetrahedron", 3, 3)
    ed.init_vertices(len(points))
    ed.init_cells(len(cells))
    for i, p in enumerate(points):
        ed.add_vertex(i, p)
    for i, c in enumerate(cells):
        ed.add_cell(i, np.array(c, dtype=np.uintp))
    ed.close()
    return mesh


def land_mesh(path):
    points, cells, _ = read_vtu(path)  # mm, as every heartcal file
    mesh = tet_mesh(points, cells)
    mesh.init(2, 3)
    markers = df.MeshFunction("size_t", mesh, 2, 0)
    for f in df.facets(mesh):
        if not f.exterior():
            continue
        x = f.midpoint()
        if abs(x.z() - 5.0) < 1e-6:
            markers[f] = 4
        elif (x.x() ** 2 + x.y() ** 2) / 8.5**2 + x.z() ** 2 / 18.5**2 < 1:
            markers[f] = 1
    return mesh, markers


def taylor_hood(mesh, markers):
    """P2-P1 on the mesh with the base (marker 4) fixed: the space, the unknown w = (u, p),
    u, p, the displacement test function and the boundary condition."""
    P2 = df.VectorElement("Lagrange", mesh.ufl_cell(), 2)
    P1 = df.FiniteElement("Lagrange", mesh.ufl_cell(), 1)
    W = df.FunctionSpace(mesh, df.MixedElement([P2, P1]))
    w = df.Function(W)
    u, p = df.split(w)
    v, _ = df.TestFunctions(W)
    bc = df.DirichletBC(W.sub(0), df.Constant((0, 0, 0)), markers, 4)
    return W, w, u, p, v, bc


def newton_by_mumps(prm, rtol=1e-10, atol=1e-9, iterations=30):
    """The reference scripts' Newton settings on a dolfin solver's parameters: MUMPS for the
    linear solves, the tolerances, and an error when it does not converge."""
    prm["linear_solver"] = "mumps"
    prm["relative_tolerance"] = rtol
    prm["absolute_tolerance"] = atol
    prm["maximum_iterations"] = iterations
    prm["error_on_nonconvergence"] = True
