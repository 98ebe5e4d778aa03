# Land et al. 2015, problem 1: the beam [0,10] x [0,1] x [0,1] mm, clamped at x = 0, under a
# follower pressure of 0.004 kPa on its bottom face z = 0.
# Mesh: heart-phantom --land-beam H (surface tags 1 clamped, 2 bottom, 3 the rest).
# Transversely isotropic Guccione with fibres along x (the mesh's cell fibre), C = 2 kPa,
# bf = 8, bt = 2, bfs = 4; nodal-pressure tetrahedron with K = 1000 C for incompressibility.
# element_fraction 0.0005: 0.05% of the volumetric energy per element (K/2000 = C/2) holds the
# nodal-pressure tetrahedron's element-volume modes, which otherwise go unstable near the
# fixed base of the resolution-3 ellipsoid at 3.6 kPa; at resolution 2 it moves the apex by
# 0.04 mm at most.
material: {law: guccione, C: 2 kPa, bf: 8, bt: 2, bfs: 4}
volume: {treatment: nodal, K: 2 MPa, element_fraction: 0.0005}
fixed: [1]
face: 2
stages:
  - {steps: 10, face_pressure: 0.004 kPa}
probes:
  tip: [10, 0.5, 1]
