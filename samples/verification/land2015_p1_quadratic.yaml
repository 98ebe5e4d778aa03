# Land et al. 2015, problem 1 (as land2015_p1.yaml) on quadratic tetrahedra: the mesh's cells
# with a node on every edge, one mean dilatation per cell (P2-P0), K = 1000 C; the follower
# pressure acts on the 6-node bottom faces. 40 load steps: in 10, Newton needs its line search
# (10 iterations per step at 0.5 mm instead of 3) for the same tip.
material: {law: guccione, C: 2 kPa, bf: 8, bt: 2, bfs: 4}
volume: {treatment: element, K: 2 MPa}
element: quadratic
fixed: [1]
face: 2
stages:
  - {steps: 40, face_pressure: 0.004 kPa}
probes:
  tip: [10, 0.5, 1]
