# Land et al. 2015, problem 2: passive inflation of the truncated ellipsoid to 10 kPa.
# Mesh: heart-phantom --land-ellipsoid (surface tags 1 endocardium, 3 epicardium, 4 base).
# Isotropic Guccione, C = 10 kPa; the benchmark's material is incompressible: here the
# nodal-pressure tetrahedron with K = 1000 C stands in for it. The base is fixed in all
# directions (the common variant, as FEniCS pulse runs it).
# element_fraction 0.0005: 0.05% of the volumetric energy per element (K/2000 = C/2) holds the
# nodal-pressure tetrahedron's element-volume modes, which otherwise go unstable near the
# fixed base of the resolution-3 ellipsoid at 3.6 kPa; at resolution 2 it moves the apex by
# 0.04 mm at most.
material: {law: guccione, C: 10 kPa, bf: 1, bt: 1, bfs: 1}
volume: {treatment: nodal, K: 10 MPa, element_fraction: 0.0005}
fixed: [4]
cavity: 1
# The load path in 12 steps (cut automatically where Newton needs it), stopping exactly at 2.8
# and 3.85 kPa, where the reference gives Taylor-Hood values on the way up. The answer does
# not depend on the steps (45 steps gave the same apexes to 10 digits at resolution 3); more
# steps only draw the path finer, at more cost.
stages:
  - {steps: 4, cavity_pressure: 2.8 kPa}
  - {steps: 2, cavity_pressure: 3.85 kPa}
  - {steps: 6, cavity_pressure: 10 kPa}
probes:
  endo_apex: [0, 0, -17]
  epi_apex: [0, 0, -20]
