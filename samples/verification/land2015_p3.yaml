# Land et al. 2015, problem 3: inflation of the truncated ellipsoid to 15 kPa, then active
# contraction with T_a = 60 kPa along the fibres at that pressure.
# Mesh: heart-phantom --land-ellipsoid (tags 1 endocardium, 3 epicardium, 4 base; cell fibre
# with the helix angle +90 deg at the endocardium to -90 deg at the epicardium, linear in the
# wall coordinate; positive = right-handed about the apex-to-base axis, as heart-fibres).
# Active stress: the second Piola-Kirchhoff T_a f0 (x) f0 (energy T_a/2 (I4f - 1)), as FEniCS
# pulse reproduces the benchmark. Transversely isotropic Guccione; nodal-pressure tetrahedron
# with K = 1000 C; base fixed in all directions.
# element_fraction 0.0005: 0.05% of the volumetric energy per element (K/2000 = C/2) holds the
# nodal-pressure tetrahedron's element-volume modes, which otherwise go unstable near the
# fixed base of the resolution-3 ellipsoid at 3.6 kPa; at resolution 2 it moves the apex by
# 0.04 mm at most.
material: {law: guccione, C: 2 kPa, bf: 8, bt: 2, bfs: 4}
volume: {treatment: nodal, K: 2 MPa, element_fraction: 0.0005}
fixed: [4]
cavity: 1
stages:
  - {steps: 40, cavity_pressure: 15 kPa}
  - {steps: 40, cavity_pressure: 15 kPa, active_tension: 60 kPa}
probes:
  endo_apex: [0, 0, -17]
  epi_apex: [0, 0, -20]
