#pragma once
// From the myocardium's boundary faces (with the label across each) to the tagged surfaces of
// DESIGN.md: tag 1 LV endocardium (faces against the LV pool), 2 RV endocardium, 3 epicardium,
// 4 base/other, and the valve rings, the boundary loops of each endocardial patch.
//
// Rules. Valves: in each ventricle the opening of larger area (of its closing fan) is the
// inflow valve (mitral, tricuspid), the other the outflow valve (aortic, pulmonary), unless
// landmarks name them (each ring takes the valve of its ventricle's nearest landmark). A
// single opening (an open base, where the two valves touch) is split in two by a chord:
// the two rings share its end nodes, and each ring's closing segment is the chord. Base:
// a face against the outside is base (4) when its outward normal is within 45 degrees of the
// long axis u (apex to the rings' barycentre) and it lies no lower along u than 1 mm below the
// lowest ring node; the other outside faces are epicardium (3). The apex is the outside vertex
// farthest from the rings' barycentre.
#include <filesystem>
#include <string>
#include <vector>

#include "heart/core/error.h"
#include "heart/mesh/image_mesher.h"

namespace heart {

enum ValveId { kNoValve = 0, kMitral = 1, kAortic = 2, kTricuspid = 3, kPulmonary = 4 };
const char* valve_name(int valve);

struct HeartLabels {
  int myocardium = 1, lv = 2, rv = 3;
};

// "myo=1,lv=2,rv=3" (any subset); InputError naming the bad item.
HeartLabels parse_labels(const std::string& text);

struct ValveLandmark {
  int valve;
  Eigen::Vector3d position;  // m
};

struct ValveRing {
  int valve;
  std::vector<int> nodes;  // mesh point ids, ordered
  double area;             // of the closing fan, m^2
  Eigen::Vector3d centre;
};

// How a ventricle's openings were read: one opening holding both valves split in two, and
// perforations (openings under 2% of the largest) left to the cavity's closing fan; openings
// of 2-5% of the largest, or a third one of any size, throw PerforatedWall.
struct OpeningReport {
  bool split = false, split_by_landmarks = false;
  double split_chord = 0, split_width = 0;  // m: the cut, and the opening's widest extent
  int perforations = 0;
  double perforation_area = 0;  // m^2
  std::vector<Eigen::Vector3d> perforation_centres;
};

// More openings than the valves: the extra ones (the smallest) at `centres`, a thin wall the
// mesh did not close. An InputError: uncaught, it says so and which landmarks would help.
class PerforatedWall : public InputError {
 public:
  PerforatedWall(const std::string& what, std::vector<Eigen::Vector3d> centres)
      : InputError(what), centres(std::move(centres)) {}
  std::vector<Eigen::Vector3d> centres;
};

struct HeartSurfaces {
  SurfaceMesh surfaces;  // cell tag; point mesh_point_id, valve
  std::vector<ValveRing> rings;
  Eigen::Vector3d apex, long_axis;
  std::vector<Triangle> by_tag[5];  // mesh point ids, outward from the myocardium
  OpeningReport lv_openings, rv_openings;
};

// InputError (naming source) for: no faces against a pool label present in the image (the
// cavity never touches the myocardium), an endocardium without an opening or with more than
// two, or a boundary that is not manifold.
HeartSurfaces tag_heart_surfaces(const LabelledMesh& m, const HeartLabels& labels, bool has_lv,
                                 bool has_rv, const std::vector<ValveLandmark>& landmarks,
                                 const std::string& source);

// valve,x_mm,y_mm,z_mm with valve one of mitral, aortic, tricuspid, pulmonary.
std::vector<ValveLandmark> read_landmarks(const std::filesystem::path& path);

// rings.vtp: one closed polyline per ring (cell valve; point mesh_point_id).
void write_rings(const std::filesystem::path& path, const Points& mesh_points,
                 const std::vector<ValveRing>& rings);

}  // namespace heart
