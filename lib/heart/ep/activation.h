#pragma once
// heart-activate's job: onsets (points or surface regions with start times) to depolarisation
// and repolarisation times on a mesh.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "heart/ep/eikonal.h"
#include "heart/io/csv.h"

namespace heart {

struct Onsets {
  std::vector<std::pair<Eigen::Vector3d, double>> points;  // m, s
  std::vector<std::pair<int, double>> regions;             // surface tag, s
};

// x_mm,y_mm,z_mm,t_ms (points) or region,t_ms (a tag of surfaces.vtp: 1/lv, 2/rv, 3/epi,
// 4/base); InputError naming the file and line otherwise.
Onsets read_onsets(const std::filesystem::path& path);

struct Restitution {
  double apd_max = 0.300;  // s
  double tau = 0.100;      // s
  double period = 0.93;    // s
};

struct Activation {
  std::vector<double> depolarisation, repolarisation;  // s, per node
  double apd = 0;                                      // s
  int restitution_beats = 0;
  std::size_t local_solves = 0;
  double solve_seconds = 0;  // the Eikonal propagation alone (wall clock)
};

// surfaces: needed for region onsets (cell tag, point mesh_point_id).
Activation activate(const TetMesh& mesh, const SurfaceMesh* surfaces, const Onsets& onsets,
                    const EikonalMedium& medium, const Restitution& restitution,
                    const std::string& mesh_source);

// quantity,value: first/last/total activation, APD, means over the whole mesh and per tag.
io::Table activation_summary(const Activation& a, const SurfaceMesh* surfaces);

}  // namespace heart
