# Land et al. 2015, problem 1: the beam [0,10] x [0,1] x [0,1] mm, clamped at x = 0, under a
# follower pressure of 0.004 kPa on its bottom face z = 0.
# Mesh: heart-phantom --land-beam H (surface tags 1 clamped, 2 bottom, 3 the rest).
# Transversely isotropic Guccione with fibres along x (the mesh's cell fibre), C = 2 kPa,
# bf = 8, bt = 2, bfs = 4; nodal-pressure tetrahedron with K = 1000 C for incompressibility.
material: {law: guccione, C: 2 kPa, bf: 8, bt: 2, bfs: 4}
volume: {treatment: nodal, K: 2 MPa}
fixed: [1]
face: 2
stages:
  - {steps: 10, face_pressure: 0.004 kPa}
probes:
  tip: [10, 0.5, 1]
