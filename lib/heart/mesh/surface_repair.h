#pragma once
// Makes a real-world cavity surface fit for heart::cavity_volume. Surfaces exported by
// model-fitting tools often come as several patches (an RV free wall and a septum, say) with
// duplicated vertices along their seams and patches facing opposite ways. repair_surface welds
// coincident vertices, orients every connected piece consistently with normals out of the
// cavity (positive closed volume), and finds the openings that remain.
#include <string>
#include <vector>

#include "heart/mesh/cavity.h"

namespace heart {

struct SurfaceReport {
  int patches = 0;            // connected pieces as given, before welding
  int components = 0;         // connected pieces after welding
  int openings = 0;           // boundary loops, each closed by a fan
  int welded_vertices = 0;    // vertices merged into another one
  int flipped_triangles = 0;  // triangles whose orientation was reversed
  int dropped_triangles = 0;  // degenerate after welding, or duplicates
  int touching_vertices = 0;  // vertices where openings touch (or one opening pinches)
};

struct RepairedSurface {
  Cavity cavity;  // indices into the input point array (a welded vertex maps to the lowest index)
  SurfaceReport report;
};

// weld_tolerance in metres; 0 welds nothing (indices already shared, as in a mesh's surfaces).
// InputError naming `source` if the surface is empty, non-manifold (an edge on three or more
// triangles) or cannot be oriented. Openings may touch at a vertex (mitral-aortic continuity).
RepairedSurface repair_surface(const Points& points, const std::vector<Triangle>& triangles,
                               double weld_tolerance, const std::string& source);

}  // namespace heart
