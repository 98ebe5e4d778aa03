#include "heart/mesh/image_mesher.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Image_3.h>
#include <CGAL/ImageIO.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Random.h>
#include <CGAL/make_mesh_3.h>

#include <cmath>
#include <cstring>
#include <unordered_map>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/mesh/tet_mesh_ops.h"

namespace heart {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Domain = CGAL::Labeled_mesh_domain_3<K>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;

// Cell size as a field: finer in the myocardium than in the blood pools and outside.
struct CellSize {
  using FT = K::FT;
  using Index = Domain::Index;
  double myo, other;
  int myo_label;
  FT operator()(const K::Point_3&, int, const Index& index) const {
    const auto* sub = boost::get<Domain::Subdomain_index>(&index);
    return sub && *sub == myo_label ? myo : other;
  }
};

}  // namespace

LabelledMesh mesh_labelled_image(const Image& img, int myo, const MeshingCriteria& c) {
  const Eigen::Matrix3d D = img.direction;
  if (!(D.transpose() * D).isApprox(Eigen::Matrix3d::Identity(), 1e-6))
    fail_input("the image's direction matrix is not orthonormal (sheared grid); resample it first");
  if (img.components != 1) fail_input("the label image has {} components, expected 1", img.components);

  // CGAL works in mm on an axis-aligned grid with its origin at voxel 0.
  _image* raw = _createImage(img.size[0], img.size[1], img.size[2], 1, img.spacing[0] / units::mm,
                             img.spacing[1] / units::mm, img.spacing[2] / units::mm, 1, WK_FIXED,
                             SGN_UNSIGNED);
  if (!raw) fail_runtime("cannot allocate the CGAL image");
  auto* data = static_cast<unsigned char*>(raw->data);
  for (std::size_t v = 0; v < img.voxels(); ++v) {
    const float l = img.data[v];
    if (l < 0 || l > 255 || l != std::floor(l))
      fail_input("label {} is not an integer in 0..255", l);
    data[v] = static_cast<unsigned char>(l);
  }
  CGAL::Image_3 image(raw);

  CGAL::get_default_random() = CGAL::Random(0);
  CGAL::Random rng(0);
  Domain domain = Domain::create_labeled_image_mesh_domain(
      image, CGAL::parameters::relative_error_bound = 1e-6, CGAL::parameters::p_rng = &rng);
  namespace p = CGAL::parameters;
  const double mm = units::mm;
  CellSize size{c.cell_size / mm, c.cell_size * c.pool_cell_factor / mm, myo};
  Criteria criteria(p::facet_angle = c.facet_angle_deg, p::facet_size = c.facet_size / mm,
                    p::facet_distance = c.facet_distance / mm,
                    p::cell_radius_edge_ratio = c.cell_radius_edge_ratio, p::cell_size = size);
  C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(
      domain, criteria, c.lloyd ? p::lloyd(p::time_limit = 0) : p::no_lloyd(),
      c.odt ? p::odt(p::time_limit = 0) : p::no_odt(),
      c.perturb ? p::perturb(p::time_limit = 0) : p::no_perturb(),
      c.exude ? p::exude(p::time_limit = 0) : p::no_exude());

  // Myocardial cells, vertices renumbered in order of first use (deterministic: the
  // triangulation's iteration order is).
  LabelledMesh out;
  std::unordered_map<Tr::Vertex_handle, int> index;
  std::vector<Eigen::Vector3d> pts;
  auto vertex_id = [&](Tr::Vertex_handle v) {
    auto [it, inserted] = index.emplace(v, static_cast<int>(pts.size()));
    if (inserted) {
      const auto& q = v->point().point();
      pts.push_back(img.origin + D * (Eigen::Vector3d(q.x(), q.y(), q.z()) * mm));
    }
    return it->second;
  };
  for (auto cit = c3t3.cells_in_complex_begin(); cit != c3t3.cells_in_complex_end(); ++cit) {
    if (c3t3.subdomain_index(cit) != myo) continue;
    Tetrahedron t;
    for (int k = 0; k < 4; ++k) t[k] = vertex_id(cit->vertex(k));
    out.mesh.tets.push_back(t);
  }
  if (out.mesh.tets.empty()) fail_input("the mesh has no myocardial tetrahedra (label {})", myo);
  out.mesh.points.resize(3, static_cast<Eigen::Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) out.mesh.points.col(i) = pts[i];
  orient_positively(out.mesh.points, out.mesh.tets);
  out.mesh.cell_data["region"] = {1, true, std::vector<double>(out.mesh.tets.size(), myo)};

  // Boundary faces with the label across them.
  for (auto cit = c3t3.cells_in_complex_begin(); cit != c3t3.cells_in_complex_end(); ++cit) {
    if (c3t3.subdomain_index(cit) != myo) continue;
    for (int i = 0; i < 4; ++i) {
      const auto n = cit->neighbor(i);
      const int across = c3t3.is_in_complex(n) ? c3t3.subdomain_index(n) : 0;
      if (across == myo) continue;
      Triangle f;
      int k = 0;
      for (int j = 0; j < 4; ++j)
        if (j != i) f[k++] = vertex_id(cit->vertex(j));
      // Orient outward: away from the opposite vertex.
      const Eigen::Vector3d a = out.mesh.points.col(f[0]), b = out.mesh.points.col(f[1]),
                            cc = out.mesh.points.col(f[2]);
      const Eigen::Vector3d opp = out.mesh.points.col(vertex_id(cit->vertex(i)));
      if ((b - a).cross(cc - a).dot(opp - a) > 0) std::swap(f[1], f[2]);
      out.boundary.push_back(f);
      out.label_across.push_back(across);
    }
  }
  return out;
}

}  // namespace heart
