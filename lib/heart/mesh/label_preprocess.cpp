#include "heart/mesh/label_preprocess.h"

#include <vtkIdTypeArray.h>
#include <vtkImageConnectivityFilter.h>
#include <vtkImageData.h>
#include <vtkImageReslice.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>

#include "heart/core/error.h"

namespace heart {
namespace {

vtkNew<vtkImageData> to_vtk(const std::vector<unsigned char>& mask, const std::array<int, 3>& n) {
  vtkNew<vtkImageData> img;
  img->SetDimensions(n[0], n[1], n[2]);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  std::copy(mask.begin(), mask.end(), static_cast<unsigned char*>(img->GetScalarPointer()));
  return img;
}

struct Components {
  std::vector<int> rank;  // per voxel: 0 outside the mask, 1 the largest component, ...
  std::vector<vtkIdType> sizes;
  std::vector<std::array<int, 6>> extents;
};

// Face-connected components of a mask, ranked by size.
Components components(const std::vector<unsigned char>& mask, const std::array<int, 3>& n) {
  auto img = to_vtk(mask, n);
  vtkNew<vtkImageConnectivityFilter> cc;
  cc->SetInputData(img);
  cc->SetScalarRange(1, 1);
  cc->SetExtractionModeToAllRegions();
  cc->SetLabelModeToSizeRank();
  cc->SetLabelScalarTypeToInt();
  cc->GenerateRegionExtentsOn();
  cc->Update();
  Components out;
  const int* labels = static_cast<const int*>(cc->GetOutput()->GetScalarPointer());
  out.rank.assign(labels, labels + mask.size());
  const vtkIdType regions = cc->GetNumberOfExtractedRegions();
  // Sizes and extents are listed by region label order; with SizeRank the label is the rank.
  vtkIdTypeArray* sizes = cc->GetExtractedRegionSizes();
  vtkIdTypeArray* ids = cc->GetExtractedRegionLabels();
  vtkIntArray* ext = cc->GetExtractedRegionExtents();
  out.sizes.assign(regions, 0);
  out.extents.assign(regions, {});
  for (vtkIdType r = 0; r < regions; ++r) {
    const vtkIdType rank = ids->GetValue(r);
    out.sizes[rank - 1] = sizes->GetValue(r);
    for (int k = 0; k < 6; ++k) out.extents[rank - 1][k] = ext->GetComponent(r, k);
  }
  return out;
}

}  // namespace

PreprocessReport preprocess_labels(Image& img, const HeartLabels& labels,
                                   const std::string& source) {
  const auto& n = img.size;
  const std::size_t nv = img.voxels();
  PreprocessReport rep;
  std::size_t counts[3] = {0, 0, 0};
  for (float v : img.data) {
    if (v == labels.myocardium)
      ++counts[0];
    else if (v == labels.lv)
      ++counts[1];
    else if (v == labels.rv)
      ++counts[2];
  }
  if (!counts[0]) fail_input("{}: no voxel has the myocardium label {}", source, labels.myocardium);
  rep.has_lv = counts[1] > 0;
  rep.has_rv = counts[2] > 0;

  auto mask_of = [&](float label) {
    std::vector<unsigned char> m(nv);
    for (std::size_t v = 0; v < nv; ++v) m[v] = img.data[v] == label;
    return m;
  };
  // 1. Largest component per label.
  for (int label : {labels.myocardium, labels.lv, labels.rv}) {
    const auto c = components(mask_of(static_cast<float>(label)), n);
    for (std::size_t v = 0; v < nv; ++v)
      if (c.rank[v] > 1) img.data[v] = 0, ++rep.removed_fragment_voxels;
  }
  // 2. Holes: background components away from the border.
  {
    const auto c = components(mask_of(0), n);
    std::vector<char> enclosed(c.sizes.size(), 0);
    for (std::size_t r = 0; r < c.sizes.size(); ++r) {
      const auto& e = c.extents[r];
      enclosed[r] =
          e[0] > 0 && e[2] > 0 && e[4] > 0 && e[1] < n[0] - 1 && e[3] < n[1] - 1 && e[5] < n[2] - 1;
    }
    for (std::size_t v = 0; v < nv; ++v)
      if (c.rank[v] > 0 && enclosed[c.rank[v] - 1])
        img.data[v] = static_cast<float>(labels.myocardium), ++rep.filled_hole_voxels;
  }
  // 3. Leaks: pool voxels touching the background (or the border), by patch.
  auto touches = [&](int i, int j, int k, float what) {
    const int d[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (const auto& o : d) {
      const int a = i + o[0], b = j + o[1], c = k + o[2];
      if (a < 0 || b < 0 || c < 0 || a >= n[0] || b >= n[1] || c >= n[2]) {
        if (what == 0) return true;
        continue;
      }
      if (img.data[img.offset(a, b, c)] == what) return true;
    }
    return false;
  };
  for (const auto& [present, label, name] :
       {std::tuple{rep.has_lv, labels.lv, "LV"}, std::tuple{rep.has_rv, labels.rv, "RV"}}) {
    if (!present) continue;
    std::vector<unsigned char> contact(nv, 0);
    bool meets_myo = false;
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          const std::size_t v = img.offset(i, j, k);
          if (img.data[v] != label) continue;
          contact[v] = touches(i, j, k, 0);
          meets_myo = meets_myo || touches(i, j, k, static_cast<float>(labels.myocardium));
        }
    if (!meets_myo)
      fail_input("{}: the {} blood pool (label {}) never touches the myocardium", source, name,
                 label);
    const auto c = components(contact, n);
    for (std::size_t v = 0; v < nv; ++v)
      if (c.rank[v] > 2) img.data[v] = static_cast<float>(labels.myocardium), ++rep.sealed_voxels;
    rep.sealed_leaks += std::max<int>(0, static_cast<int>(c.sizes.size()) - 2);
  }
  return rep;
}

Image resample_labels(const Image& img, double spacing) {
  if (!(spacing > 0)) fail_input("--resample must be positive");
  vtkNew<vtkImageData> in;
  in->SetDimensions(img.size[0], img.size[1], img.size[2]);
  in->SetSpacing(img.spacing[0], img.spacing[1], img.spacing[2]);
  in->SetOrigin(0, 0, 0);
  in->AllocateScalars(VTK_FLOAT, 1);
  std::copy(img.data.begin(), img.data.end(), static_cast<float*>(in->GetScalarPointer()));
  vtkNew<vtkImageReslice> r;
  r->SetInputData(in);
  r->SetOutputSpacing(spacing, spacing, spacing);
  r->SetOutputOrigin(0, 0, 0);
  int ext[6] = {0, 0, 0, 0, 0, 0};
  for (int a = 0; a < 3; ++a)
    ext[2 * a + 1] =
        static_cast<int>(std::floor((img.size[a] - 1) * img.spacing[a] / spacing + 1e-9));
  r->SetOutputExtent(ext);
  r->SetInterpolationModeToNearestNeighbor();
  r->Update();
  Image out = img;
  out.spacing = Eigen::Vector3d::Constant(spacing);
  for (int a = 0; a < 3; ++a) out.size[a] = ext[2 * a + 1] + 1;
  const float* d = static_cast<const float*>(r->GetOutput()->GetScalarPointer());
  out.data.assign(d, d + out.voxels());
  return out;
}

}  // namespace heart
