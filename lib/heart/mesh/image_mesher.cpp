#include "heart/mesh/image_mesher.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/ImageIO.h>
#include <CGAL/Image_3.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_3/initialize_triangulation_from_gray_image.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Random.h>
#include <CGAL/Spatial_sort_traits_adapter_3.h>
#include <CGAL/hilbert_sort.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/refine_mesh_3.h>

#include <spdlog/spdlog.h>
#include <vtkImageData.h>
#include <vtkImageGaussianSmooth.h>
#include <vtkNew.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/image/distance_transform.h"
#include "heart/mesh/tet_mesh_ops.h"

namespace heart {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Domain = CGAL::Labeled_mesh_domain_3<K>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;

// The triangulation's order is spatially random: a cell's nodes lay thousands of numbers
// apart, and every stage that gathers or scatters per cell (assembly above all) missed the
// cache on each node. Numbers the nodes along a Hilbert curve (CGAL's, median policy:
// deterministic) and the cells by their sorted nodes, so that neighbours are near in memory.
void number_for_locality(std::vector<Eigen::Vector3d>& pts, std::vector<Tetrahedron>& tets) {
  std::vector<K::Point_3> p;
  p.reserve(pts.size());
  for (const auto& q : pts) p.emplace_back(q.x(), q.y(), q.z());
  std::vector<std::size_t> order(pts.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  using Traits =
      CGAL::Spatial_sort_traits_adapter_3<K, CGAL::Pointer_property_map<K::Point_3>::type>;
  CGAL::hilbert_sort(order.begin(), order.end(), Traits(CGAL::make_property_map(p)));
  std::vector<int> renumbered(pts.size());
  std::vector<Eigen::Vector3d> sorted(pts.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    renumbered[order[i]] = static_cast<int>(i);
    sorted[i] = pts[order[i]];
  }
  pts.swap(sorted);
  // Each cell with its sorted nodes as the key (no two cells share all four).
  std::vector<std::pair<Tetrahedron, Tetrahedron>> keyed(tets.size());
  for (std::size_t c = 0; c < tets.size(); ++c) {
    for (int k = 0; k < 4; ++k) keyed[c].second[k] = renumbered[tets[c][k]];
    keyed[c].first = keyed[c].second;
    std::sort(keyed[c].first.begin(), keyed[c].first.end());
  }
  std::sort(keyed.begin(), keyed.end());
  for (std::size_t c = 0; c < tets.size(); ++c) tets[c] = keyed[c].second;
}

// A size (in CGAL's mm) that is `uniform` but no more than `per_thickness` times the wall's
// local thickness at the point (nearest voxel), and never below `floor`; half that within any
// of the balls `finer` (centre and radius in CGAL's frame, mm).
struct WallSizing {
  const std::vector<float>* thickness;  // m per voxel; empty: uniform
  std::array<int, 3> n;
  Eigen::Vector3d spacing_mm;
  double uniform, floor, per_thickness;
  const std::vector<Eigen::Vector4d>* finer;
  double operator()(const K::Point_3& p, int, const Domain::Index&) const {
    double scale = 1;
    for (const auto& b : *finer)
      if ((Eigen::Vector3d(p.x(), p.y(), p.z()) - b.head<3>()).norm() < b[3]) scale = 0.5;
    if (thickness->empty()) return scale * uniform;
    int idx[3];
    for (int a = 0; a < 3; ++a)
      idx[a] = std::clamp(static_cast<int>(std::lround(p[a] / spacing_mm[a])), 0, n[a] - 1);
    const float t =
        (*thickness)[(static_cast<std::size_t>(idx[2]) * n[1] + idx[1]) * n[0] + idx[0]];
    if (!std::isfinite(t)) return scale * uniform;
    return scale * std::clamp(per_thickness * t / units::mm, floor, uniform);
  }
};

}  // namespace

LabelledMesh mesh_labelled_image(const Image& img, int myo, const MeshingCriteria& c) {
  const Eigen::Matrix3d D = img.direction;
  if (!(D.transpose() * D).isApprox(Eigen::Matrix3d::Identity(), 1e-6))
    fail_input("the image's direction matrix is not orthonormal (sheared grid); resample it first");
  if (img.components != 1)
    fail_input("the label image has {} components, expected 1", img.components);

  for (float l : img.data)
    if (l < 0 || l > 255 || l != std::floor(l))
      fail_input("label {} is not an integer in 0..255", l);
  // The myocardium's signed distance (positive inside), meshed as its zero level set: a
  // two-material interface. Meshing all labels instead puts three-label junctions
  // (myocardium, pool, outside) at every valve rim and RV insertion, where CGAL 5.5, without
  // feature protection for images, pinches the boundary. A signed distance rather than the
  // smoothed indicator: a Gaussian of sigma 1.2 mm on the indicator takes a wall of two
  // 1.5 mm voxels below its 0.5 level and perforates it, while the distance's ridge stays
  // at the wall's half thickness. Its light smoothing (against the voxel staircase) is
  // clipped so that no voxel changes side: no wall the labels hold can open.
  std::vector<unsigned char> mask(img.voxels());
  for (std::size_t v = 0; v < img.voxels(); ++v) mask[v] = img.data[v] == myo;
  const double h_max = img.spacing.maxCoeff(), h_min = img.spacing.minCoeff();
  const std::vector<float> phi = signed_distance(mask, img.size, img.spacing, 8 * h_max);
  // Two smoothings: sigma (default max(1 mm, 0.8 x the largest spacing), as the indicator's
  // was, for a smooth surface the mechanics can deform) where walls are thick, and half a
  // voxel where they are thin (under four voxels), blended in between: the stronger one
  // flattens a two-voxel wall's ridge toward the clip and let CGAL perforate it.
  const double sigma = c.smoothing >= 0 ? c.smoothing : std::max(1e-3, 0.8 * h_max);
  const double sigma_thin = std::min(sigma, 0.5 * h_max);
  auto gaussian = [&](double s) {
    if (s <= 0) return phi;
    vtkNew<vtkImageData> field;
    field->SetDimensions(img.size[0], img.size[1], img.size[2]);
    field->AllocateScalars(VTK_FLOAT, 1);
    std::copy(phi.begin(), phi.end(), static_cast<float*>(field->GetScalarPointer()));
    vtkNew<vtkImageGaussianSmooth> smooth;
    smooth->SetInputData(field);
    smooth->SetDimensionality(3);
    smooth->SetStandardDeviations(s / img.spacing[0], s / img.spacing[1], s / img.spacing[2]);
    smooth->SetRadiusFactors(3, 3, 3);
    smooth->Update();
    const float* f = static_cast<const float*>(smooth->GetOutput()->GetScalarPointer());
    return std::vector<float>(f, f + img.voxels());
  };
  const std::vector<float> strong = gaussian(sigma);
  const std::vector<float> light = sigma_thin < sigma ? gaussian(sigma_thin) : strong;
  // Thickness for the blend and the sizes below (balls painted up to 4 voxels, or the sizes).
  const std::vector<float> thickness =
      local_thickness(mask, phi, img.size, img.spacing,
                      std::max({4 * h_max, c.facet_size * 1.01, c.cell_size * 1.01}));
  // Values in mm, as CGAL's frame; every voxel at least a quarter voxel on its own side.
  const float keep = static_cast<float>(0.25 * h_min / units::mm);
  std::vector<float> level(img.voxels());
  for (std::size_t v = 0; v < img.voxels(); ++v) {
    const double t = std::isfinite(thickness[v]) ? thickness[v] : 1e9;
    const double w = std::clamp((t - 2 * h_max) / (2 * h_max), 0.0, 1.0);  // 1: thick
    const float f = static_cast<float>((w * strong[v] + (1 - w) * light[v]) / units::mm);
    level[v] = mask[v] ? std::max(f, keep) : std::min(f, -keep);
  }

  // CGAL works in mm on an axis-aligned grid with its origin at voxel 0.
  _image* raw = _createImage(img.size[0], img.size[1], img.size[2], 1, img.spacing[0] / units::mm,
                             img.spacing[1] / units::mm, img.spacing[2] / units::mm, 4, WK_FLOAT,
                             SGN_UNKNOWN);
  if (!raw) fail_runtime("cannot allocate the CGAL image");
  std::copy(level.begin(), level.end(), static_cast<float*>(raw->data));
  CGAL::Image_3 image(raw);

  CGAL::get_default_random() = CGAL::Random(0);
  CGAL::Random rng(0);
  Domain domain = Domain::create_gray_image_mesh_domain(
      image, CGAL::parameters::iso_value = 0.0,
      CGAL::parameters::value_outside = -8 * h_max / units::mm,
      CGAL::parameters::relative_error_bound = 1e-6, CGAL::parameters::p_rng = &rng);
  namespace p = CGAL::parameters;
  const double mm = units::mm;
  // Sizes as fields: no larger than the local wall thickness, so that a wall thinner than the
  // sizes asked for is sampled densely enough on both its sides (a coarse restricted
  // Delaunay surface of a thin sheet joins them and perforates it). Twice the thickness was
  // tried: it perforated the 2.5 mm wall at 20k (docs/meshing.md).
  if (c.thin_wall_sizing && spdlog::should_log(spdlog::level::debug)) {
    std::vector<float> in;
    for (std::size_t v = 0; v < mask.size(); ++v)
      if (mask[v]) in.push_back(thickness[v]);
    std::sort(in.begin(), in.end());
    spdlog::debug(
        "local thickness (mm) of the myocardium's voxels: 1% {:.2f}, 10% {:.2f}, median {:.2f}",
        in[in.size() / 100] / mm, in[in.size() / 10] / mm, in[in.size() / 2] / mm);
  }
  const std::vector<float> no_sizing;
  const std::vector<float>* sizing = c.thin_wall_sizing ? &thickness : &no_sizing;
  std::vector<Eigen::Vector4d> finer;  // in CGAL's frame
  for (const auto& b : c.finer) {
    Eigen::Vector4d g;
    g << D.transpose() * (b.centre - img.origin) / mm, b.radius / mm;
    finer.push_back(g);
  }
  const WallSizing facet_size{
      sizing, img.size, img.spacing / mm, c.facet_size / mm, 0.5 * h_min / mm, 1.0, &finer};
  const WallSizing facet_distance{sizing,
                                  img.size,
                                  img.spacing / mm,
                                  c.facet_distance / mm,
                                  0.05 * h_min / mm,
                                  c.facet_distance / c.facet_size,
                                  &finer};
  const WallSizing cell_size{sizing, img.size, img.spacing / mm, c.cell_size / mm, 0.5 * h_min / mm,
                             1.0,    &finer};
  Criteria criteria(p::facet_angle = c.facet_angle_deg, p::facet_size = facet_size,
                    p::facet_distance = facet_distance,
                    p::cell_radius_edge_ratio = c.cell_radius_edge_ratio, p::cell_size = cell_size);
  // Seeds from every connected component of the image (CGAL's default initial points shoot
  // rays from the bounding box's centre and find nothing when that centre is in a cavity).
  C3t3 c3t3;
  {
    // CGAL's initialiser reports on std::cout; keep stdout clean for pipelines.
    struct Silence {
      std::ostringstream sink;
      std::streambuf* saved = std::cout.rdbuf(sink.rdbuf());
      ~Silence() { std::cout.rdbuf(saved); }
    } silence;
    initialize_triangulation_from_gray_image(c3t3, domain, image, criteria, 0.0f, float());
  }
  if (c3t3.triangulation().number_of_vertices() == 0)
    fail_input("no myocardium found to seed the mesh (label {})", myo);
  // A bound on the vertices, so that a surface that asks for ever more points (voxel-scale
  // detail, a wrong spacing: one such run grew to 21.7 GB in 13 minutes) stops with a
  // reason: 20 times what the uniform sizes would give, and at least 200,000 (about
  // 200 MB of triangulation).
  std::size_t myo_voxels = 0;
  for (unsigned char m : mask) myo_voxels += m;
  const double volume_mm3 = myo_voxels * img.spacing.prod() / (mm * mm * mm);
  const double h_mm = std::min(c.facet_size, c.cell_size) / mm;
  const auto max_vertices = static_cast<std::size_t>(
      std::clamp(20 * volume_mm3 / (0.2 * h_mm * h_mm * h_mm) / 4, 5e4, 5e6));
  CGAL::Mesh_error_code error = CGAL::CGAL_MESH_3_NO_ERROR;
  CGAL::refine_mesh_3(c3t3, domain, criteria, c.lloyd ? p::lloyd(p::time_limit = 0) : p::no_lloyd(),
                      c.odt ? p::odt(p::time_limit = 0) : p::no_odt(),
                      c.perturb ? p::perturb(p::time_limit = 0) : p::no_perturb(),
                      c.exude ? p::exude(p::time_limit = 0) : p::no_exude(),
                      c.manifold ? p::manifold() : p::non_manifold(),
                      p::mesh_3_options(p::maximal_number_of_vertices = max_vertices,
                                        p::pointer_to_error_code = &error));
  if (error == CGAL::CGAL_MESH_3_MAXIMAL_NUMBER_OF_VERTICES_REACHED)
    fail_input(
        "meshing stopped at its bound of {} vertices (20 times what sizes of {:.2f} mm need "
        "for {:.0f} mL of myocardium, and at least 50,000): the label surface asks for far "
        "more points than the sizes (a tiny --facet-distance, walls thinner than half a "
        "voxel, or a wrong voxel spacing in the header)",
        c3t3.triangulation().number_of_vertices(), h_mm, volume_mm3 / 1000);

  // Myocardial cells, vertices numbered in order of first use (deterministic: the
  // triangulation's iteration order is), then renumbered below.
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
    if (c3t3.subdomain_index(cit) != 1) continue;
    Tetrahedron t;
    for (int k = 0; k < 4; ++k) t[k] = vertex_id(cit->vertex(k));
    out.mesh.tets.push_back(t);
  }
  if (out.mesh.tets.empty()) fail_input("the mesh has no myocardial tetrahedra (label {})", myo);
  number_for_locality(pts, out.mesh.tets);
  out.mesh.points.resize(3, static_cast<Eigen::Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) out.mesh.points.col(i) = pts[i];
  orient_positively(out.mesh.points, out.mesh.tets);
  out.mesh.cell_data["region"] = {1, true, std::vector<double>(out.mesh.tets.size(), myo)};

  // Boundary faces, and the label across each: the first non-myocardial voxel met stepping
  // out along the face's normal (up to two voxels).
  const double step = 0.5 * img.spacing.minCoeff();
  auto label_at = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d ijk = img.point_to_index(p);
    int idx[3];
    for (int a = 0; a < 3; ++a) {
      idx[a] = static_cast<int>(std::lround(ijk[a]));
      if (idx[a] < 0 || idx[a] >= img.size[a]) return 0;
    }
    return static_cast<int>(img.data[img.offset(idx[0], idx[1], idx[2])]);
  };
  out.pinch_tets_removed = remove_pinches(out.mesh);
  // Pieces the mesher leaves apart from the heart (a thin wall's stair-cased edge on a rotated
  // grid, say) would have no onset to activate them and nothing to hold them.
  out.island_tets_removed = remove_islands(out.mesh);
  for (const auto& face : boundary_faces(out.mesh)) {
    const Triangle& f = face.tri;
    const Eigen::Vector3d a = out.mesh.points.col(f[0]), b = out.mesh.points.col(f[1]),
                          cc = out.mesh.points.col(f[2]);
    const Eigen::Vector3d normal = (b - a).cross(cc - a).normalized();
    const Eigen::Vector3d centre = (a + b + cc) / 3;
    int across = 0;
    for (int s = 1; s <= 4; ++s)
      if (const int l = label_at(centre + s * step * normal); l != myo) {
        across = l;
        break;
      }
    out.boundary.push_back(f);
    out.label_across.push_back(across);
  }
  return out;
}

}  // namespace heart
