# Arostica et al. 2025, "A software benchmark for cardiac elastodynamics" (CMAME 435, 117485),
# the monoventricular problem, step 0B: the cavity pressure alone (no active stress).
# Mesh: heart-phantom --arostica-ellipsoid --gmsh on arostica_ellipsoid.geo's Gmsh mesh (or
# --resolution N; the benchmark's frame: long axis x, apex at -x; tags 1 endocardium,
# 3 epicardium, 4 base; cell fibre and sheet of the benchmark).
# Every constant as the benchmark's tables give them (and svMultiPhysics' LV_HolzapfelOgden_active
# and finsberg/cardiac_benchmark state them): Holzapfel-Ogden with its fibre terms in C and the
# smoothed switch k = 100; the ST91 penalty kappa = 1e6 Pa; Kelvin-Voigt eta = 100 Pa s on E;
# rho = 1000 kg/m^3; Robin supports: epicardium normal only (1e8 Pa/m, 5e3 Pa s/m), base in
# all directions (1e5 Pa/m, 5e3 Pa s/m); the endocardial follower pressure and the fibre
# stress tau f0 (x) f0 from the benchmark's ODEs. The nodal-pressure tetrahedron (volume:
# nodal) keeps the linear cells from locking; BDF2 at the benchmark's 1 ms.
material: {law: holzapfel_ogden, a: 59 Pa, b: 8.023, af: 18472 Pa, bf: 16.026, as: 2481 Pa,
           bs: 11.12, afs: 216 Pa, bfs: 11.436, k: 100}
volume: {treatment: nodal, K: 1 MPa, energy: st91}
springs:
  - {tag: 3, stiffness: 1e8 Pa/m, damping: 5e3 Pa*s/m, direction: normal}
  - {tag: 4, stiffness: 1e5 Pa/m, damping: 5e3 Pa*s/m}
face: 1
dynamics:
  duration: 1 s
  step: 1 ms
  output_interval: 10 ms
  density: 1000 kg/m^3
  viscosity: 100 Pa*s
  scheme: bdf2
  face_pressure: {t_sys: 0.17 s, t_dias: 0.484 s, gamma: 5 ms, alpha_max: 5 1/s,
                  alpha_min: -30 1/s, alpha_pre: 5 1/s, alpha_mid: 1 1/s, sigma_pre: 7 kPa,
                  sigma_mid: 16 kPa}
probes:
  p0: [25, 30, 0]
  p1: [0, 30, 0]
newton: {tolerance: 1e-8}
