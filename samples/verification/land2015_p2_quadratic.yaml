# Land et al. 2015, problem 2 (as land2015_p2.yaml) on quadratic tetrahedra: the mesh's cells
# with a node on every edge (10 nodes, straight-sided), one mean dilatation per cell (P2-P0),
# K = 1000 C. No element-volume modes to hold, so no element_fraction.
material: {law: guccione, C: 10 kPa, bf: 1, bt: 1, bfs: 1}
volume: {treatment: element, K: 10 MPa}
element: quadratic
fixed: [4]
cavity: 1
stages:
  - {steps: 4, cavity_pressure: 2.8 kPa}
  - {steps: 2, cavity_pressure: 3.85 kPa}
  - {steps: 6, cavity_pressure: 10 kPa}
probes:
  endo_apex: [0, 0, -17]
  epi_apex: [0, 0, -20]
