// Arostica et al. 2025, monoventricular problem: the truncated prolate ellipsoid (mm), the
// benchmark's frame (long axis x, apex at -x), meshed as the benchmark's toolkit meshes it:
// the wall's meridian section revolved about x in four quarter turns, element size h at the
// base rims and h/2 at the apex. Physical tags as heartcal's: volume 1; surfaces
// 1 endocardium, 3 epicardium, 4 base.
//   gmsh -3 -setnumber h 5 arostica_ellipsoid.geo -o lv.msh
If (!Exists(h))
  h = 5;
EndIf
Mesh.ElementOrder = 1;
Mesh.Optimize = 1;
Geometry.CopyMeshingMethod = 1;

o = newp; Point(o) = {0, 0, 0};
// The rims' points in the plane z = 0: (r_long cos mu, r_short sin mu).
endo_apex = newp; Point(endo_apex) = {-90, 0, 0, h / 2};
endo_rim = newp; Point(endo_rim) = {90 * 5 / 17, -25 * Sqrt(1 - (5 / 17)^2), 0, h};
epi_apex = newp; Point(epi_apex) = {-97, 0, 0, h / 2};
epi_rim = newp; Point(epi_rim) = {97 * 5 / 20, -35 * Sqrt(1 - (5 / 20)^2), 0, h};

l_apex = newl; Line(l_apex) = {endo_apex, epi_apex};
l_base = newl; Line(l_base) = {endo_rim, epi_rim};
l_endo = newl; Ellipse(l_endo) = {endo_apex, o, endo_apex, endo_rim};
l_epi = newl; Ellipse(l_epi) = {epi_apex, o, epi_apex, epi_rim};
loop = newll; Curve Loop(loop) = {l_apex, l_epi, -l_base, -l_endo};
section = news; Plane Surface(section) = {loop};

volumes[] = {}; endos[] = {}; epis[] = {}; bases[] = {};
s = section;
For i In {0 : 3}
  out[] = Extrude {{1, 0, 0}, {0, 0, 0}, Pi / 2} { Surface{s}; };
  s = out[0];
  volumes[i] = out[1];
  epis[i] = out[2];
  bases[i] = out[3];
  endos[i] = out[4];
EndFor
Physical Volume(1) = {volumes[]};
Physical Surface(1) = {endos[]};
Physical Surface(3) = {epis[]};
Physical Surface(4) = {bases[]};
