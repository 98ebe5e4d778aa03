#include "heart/io/image_files.h"

#include <nifti2_io.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>

#include "heart/core/error.h"
#include "heart/core/units.h"
#include "heart/io/files.h"
#include "heart/io/input_limits.h"

namespace heart::io {
namespace fs = std::filesystem;

namespace {

int bytes_of(PixelType t) {
  switch (t) {
    case PixelType::UInt8:
    case PixelType::Int8:
      return 1;
    case PixelType::UInt16:
    case PixelType::Int16:
      return 2;
    case PixelType::UInt32:
    case PixelType::Int32:
    case PixelType::Float32:
      return 4;
    case PixelType::Float64:
      return 8;
  }
  return 4;
}

template <class T>
void decode_as(const unsigned char* raw, std::size_t n, std::vector<float>& out) {
  for (std::size_t i = 0; i < n; ++i) {
    T v;
    std::memcpy(&v, raw + i * sizeof(T), sizeof(T));
    out[i] = static_cast<float>(v);
  }
}

std::vector<float> decode(const unsigned char* raw, std::size_t n, PixelType t) {
  std::vector<float> out(n);
  switch (t) {
    case PixelType::UInt8:
      decode_as<uint8_t>(raw, n, out);
      break;
    case PixelType::Int8:
      decode_as<int8_t>(raw, n, out);
      break;
    case PixelType::UInt16:
      decode_as<uint16_t>(raw, n, out);
      break;
    case PixelType::Int16:
      decode_as<int16_t>(raw, n, out);
      break;
    case PixelType::UInt32:
      decode_as<uint32_t>(raw, n, out);
      break;
    case PixelType::Int32:
      decode_as<int32_t>(raw, n, out);
      break;
    case PixelType::Float32:
      decode_as<float>(raw, n, out);
      break;
    case PixelType::Float64:
      decode_as<double>(raw, n, out);
      break;
  }
  return out;
}

template <class T>
void encode_as(const std::vector<float>& in, unsigned char* raw) {
  for (std::size_t i = 0; i < in.size(); ++i) {
    const T v = std::is_integral_v<T> ? static_cast<T>(std::lround(in[i])) : static_cast<T>(in[i]);
    std::memcpy(raw + i * sizeof(T), &v, sizeof(T));
  }
}

std::vector<unsigned char> encode(const std::vector<float>& in, PixelType t) {
  std::vector<unsigned char> raw(in.size() * bytes_of(t));
  switch (t) {
    case PixelType::UInt8:
      encode_as<uint8_t>(in, raw.data());
      break;
    case PixelType::Int8:
      encode_as<int8_t>(in, raw.data());
      break;
    case PixelType::UInt16:
      encode_as<uint16_t>(in, raw.data());
      break;
    case PixelType::Int16:
      encode_as<int16_t>(in, raw.data());
      break;
    case PixelType::UInt32:
      encode_as<uint32_t>(in, raw.data());
      break;
    case PixelType::Int32:
      encode_as<int32_t>(in, raw.data());
      break;
    case PixelType::Float32:
      encode_as<float>(in, raw.data());
      break;
    case PixelType::Float64:
      encode_as<double>(in, raw.data());
      break;
  }
  return raw;
}

void check_geometry(const Image& img, const fs::path& path) {
  for (int a = 0; a < 3; ++a) {
    if (img.size[a] <= 0)
      fail_input("{}: image size along axis {} is {}", path.string(), a, img.size[a]);
    if (!(img.spacing[a] > 0))
      fail_input("{}: voxel spacing along axis {} is {}, expected > 0", path.string(), a,
                 img.spacing[a] / units::mm);
  }
  if (!img.origin.allFinite() || !img.direction.allFinite())
    fail_input("{}: the image's origin or direction is not finite", path.string());
  if (std::abs(img.direction.determinant()) < 1e-6)
    fail_input("{}: the direction matrix is singular", path.string());
}

// The image's voxel count and components against the limits, before anything is allocated.
void check_image_size(const fs::path& path, const std::array<double, 3>& dims, double components) {
  const auto& limits = input_limits();
  for (int a = 0; a < 3; ++a) {
    if (!(dims[a] >= 1))
      fail_input("{}: image size along axis {} is {}, expected >= 1", path.string(), a, dims[a]);
    check_count(path, fmt::format("the image size along axis {}", a), dims[a], limits.voxels,
                "voxels");
  }
  if (!(components >= 1))
    fail_input("{}: {} components per voxel, expected >= 1", path.string(), components);
  check_count(path, "the components per voxel", components, limits.components, "components");
  check_count(path, "the voxel values (voxels x components)",
              dims[0] * dims[1] * dims[2] * components, limits.voxels, "voxels");
}

// ---------------------------------------------------------------- MetaImage
// Hand-written: VTK 9.1's MetaImage reader and writer drop TransformMatrix (the direction), and
// real label maps and displacement fields are oblique. The format is a text header and raw or
// zlib-compressed voxels.

const std::map<std::string, PixelType> kMetTypes = {
    {"MET_UCHAR", PixelType::UInt8},   {"MET_CHAR", PixelType::Int8},
    {"MET_USHORT", PixelType::UInt16}, {"MET_SHORT", PixelType::Int16},
    {"MET_UINT", PixelType::UInt32},   {"MET_INT", PixelType::Int32},
    {"MET_FLOAT", PixelType::Float32}, {"MET_DOUBLE", PixelType::Float64},
};

std::vector<double> numbers_of(const std::string& value, std::size_t expected,
                               const std::string& key, const fs::path& path) {
  std::istringstream in(value);
  std::vector<double> out;
  double v;
  while (out.size() <= expected && in >> v) out.push_back(v);
  if (out.size() != expected || !in.eof() ||
      !std::all_of(out.begin(), out.end(), [](double x) { return std::isfinite(x); }))
    fail_input("{}: header key {} = '{}', expected {} numbers", path.string(), key, value,
               expected);
  return out;
}

bool truth_of(const std::string& v) {
  return v == "True" || v == "true" || v == "1";
}

Image read_metaimage(const fs::path& path) {
  std::ifstream in = open_input(path, true);
  std::map<std::string, std::string> header;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto eq = line.find('=');
    if (eq == std::string::npos) {
      if (line.find_first_not_of(" \t") == std::string::npos) continue;
      fail_input("{}:{}: expected 'Key = Value' in the MetaImage header", path.string(), lineno);
    }
    auto strip = [](std::string s) {
      s.erase(0, s.find_first_not_of(" \t"));
      s.erase(s.find_last_not_of(" \t") + 1);
      return s;
    };
    const std::string key = strip(line.substr(0, eq)), value = strip(line.substr(eq + 1));
    header[key] = value;
    if (key == "ElementDataFile") break;
  }
  auto get = [&](const std::string& key) -> std::string {
    auto it = header.find(key);
    if (it == header.end()) fail_input("{}: MetaImage header has no {}", path.string(), key);
    return it->second;
  };
  auto get_any = [&](std::initializer_list<const char*> keys, const std::string& dflt) {
    for (const char* k : keys)
      if (header.count(k)) return header[k];
    return dflt;
  };
  if (header.count("ObjectType") && header["ObjectType"] != "Image")
    fail_input("{}: ObjectType = {}, expected Image", path.string(), header["ObjectType"]);
  const double ndims_read = numbers_of(get("NDims"), 1, "NDims", path)[0];
  if (ndims_read != 2 && ndims_read != 3)
    fail_input("{}: NDims = {}, expected 2 or 3", path.string(), ndims_read);
  const int ndims = static_cast<int>(ndims_read);

  Image img;
  const auto dims = numbers_of(get("DimSize"), ndims, "DimSize", path);
  const double channels =
      numbers_of(get_any({"ElementNumberOfChannels"}, "1"), 1, "ElementNumberOfChannels", path)[0];
  check_image_size(path, {dims[0], dims[1], ndims == 3 ? dims[2] : 1}, channels);
  const auto spacing =
      numbers_of(get_any({"ElementSpacing", "ElementSize"}, ""), ndims, "ElementSpacing", path);
  const auto offset =
      numbers_of(get_any({"Offset", "Origin", "Position"}, ndims == 3 ? "0 0 0" : "0 0"), ndims,
                 "Offset", path);
  const std::string identity = ndims == 3 ? "1 0 0 0 1 0 0 0 1" : "1 0 0 1";
  const auto tm = numbers_of(get_any({"TransformMatrix", "Rotation", "Orientation"}, identity),
                             ndims * ndims, "TransformMatrix", path);
  for (int a = 0; a < ndims; ++a) {
    img.size[a] = static_cast<int>(dims[a]);
    img.spacing[a] = spacing[a] * units::mm;
    img.origin[a] = offset[a] * units::mm;
    // Row a of TransformMatrix is the direction of axis a (ITK's MetaImageIO convention).
    for (int b = 0; b < ndims; ++b) img.direction(b, a) = tm[a * ndims + b];
  }
  if (ndims == 2) img.size[2] = 1;
  img.components = static_cast<int>(channels);
  const std::string type = get("ElementType");
  auto t = kMetTypes.find(type);
  if (t == kMetTypes.end())
    fail_input("{}: ElementType = {} is not supported (expected MET_UCHAR ... MET_DOUBLE)",
               path.string(), type);
  img.pixel = t->second;
  check_geometry(img, path);

  const bool msb = truth_of(get_any({"BinaryDataByteOrderMSB", "ElementByteOrderMSB"}, "False"));
  const bool compressed = truth_of(get_any({"CompressedData"}, "False"));
  const std::string data_file = get("ElementDataFile");
  const std::size_t n = img.voxels() * img.components;
  const std::size_t nbytes = n * bytes_of(img.pixel);

  std::vector<unsigned char> stored;
  auto slurp = [&](std::istream& s) {
    stored.assign(std::istreambuf_iterator<char>(s), std::istreambuf_iterator<char>());
  };
  if (data_file == "LOCAL") {
    slurp(in);
  } else {
    if (data_file == "LIST" || data_file.find('%') != std::string::npos)
      fail_input("{}: ElementDataFile = {}: only LOCAL or one data file is supported",
                 path.string(), data_file);
    std::ifstream raw = open_input(path.parent_path() / data_file, true);
    slurp(raw);
  }

  std::vector<unsigned char> bytes;
  if (compressed) {
    std::size_t in_len = stored.size();
    if (header.count("CompressedDataSize")) {
      const double claimed =
          numbers_of(header["CompressedDataSize"], 1, "CompressedDataSize", path)[0];
      if (claimed >= 0 && claimed < static_cast<double>(in_len))
        in_len = static_cast<std::size_t>(claimed);
    }
    // No more than zlib can make of the bytes there are, before the buffer is allocated.
    check_inflation(path, "the voxel data", static_cast<double>(nbytes),
                    static_cast<double>(in_len));
    bytes.resize(nbytes);
    uLongf out_len = nbytes;
    if (uncompress(bytes.data(), &out_len, stored.data(), in_len) != Z_OK || out_len != nbytes)
      fail_input("{}: compressed voxel data is corrupt or shorter than DimSize says ({} bytes)",
                 path.string(), nbytes);
  } else {
    if (stored.size() < nbytes)
      fail_input("{}: {} bytes of voxel data, expected {} from DimSize and ElementType",
                 path.string(), stored.size(), nbytes);
    stored.resize(nbytes);
    bytes = std::move(stored);
  }
  if (msb) {
    const int w = bytes_of(img.pixel);
    for (std::size_t i = 0; i < n; ++i) std::reverse(&bytes[i * w], &bytes[i * w] + w);
  }
  img.data = decode(bytes.data(), n, img.pixel);
  return img;
}

void write_metaimage(const fs::path& path, const Image& img) {
  std::string type;
  for (const auto& [name, t] : kMetTypes)
    if (t == img.pixel) type = name;
  const std::vector<unsigned char> raw = encode(img.data, img.pixel);
  uLongf clen = compressBound(raw.size());
  std::vector<unsigned char> packed(clen);
  if (compress2(packed.data(), &clen, raw.data(), raw.size(), Z_DEFAULT_COMPRESSION) != Z_OK)
    fail_runtime("{}: zlib compression failed", path.string());

  std::ofstream out = open_output(path, true);
  auto vec = [](const Eigen::Vector3d& v, double scale) {
    return fmt::format("{:.10g} {:.10g} {:.10g}", v[0] / scale, v[1] / scale, v[2] / scale);
  };
  out << "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
      << "CompressedData = True\nCompressedDataSize = " << clen << "\n"
      << "TransformMatrix =";
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) out << fmt::format(" {:.12g}", img.direction(b, a));
  out << "\nOffset = " << vec(img.origin, units::mm) << "\nCenterOfRotation = 0 0 0\n"
      << "AnatomicalOrientation = RAI\n"
      << "ElementSpacing = " << vec(img.spacing, units::mm) << "\n"
      << fmt::format("DimSize = {} {} {}\n", img.size[0], img.size[1], img.size[2]);
  if (img.components > 1) out << "ElementNumberOfChannels = " << img.components << "\n";
  out << "ElementType = " << type << "\nElementDataFile = LOCAL\n";
  out.write(reinterpret_cast<const char*>(packed.data()), static_cast<std::streamsize>(clen));
  close_output(out, path);
}

// ---------------------------------------------------------------- NIfTI (through nifticlib)

const std::map<int, PixelType> kNiftiTypes = {
    {DT_UINT8, PixelType::UInt8},     {DT_INT8, PixelType::Int8},
    {DT_UINT16, PixelType::UInt16},   {DT_INT16, PixelType::Int16},
    {DT_UINT32, PixelType::UInt32},   {DT_INT32, PixelType::Int32},
    {DT_FLOAT32, PixelType::Float32}, {DT_FLOAT64, PixelType::Float64},
};

const Eigen::Matrix3d kRasToLps = Eigen::Vector3d(-1, -1, 1).asDiagonal();

struct NiftiDeleter {
  void operator()(nifti_image* nim) const { nifti_image_free(nim); }
};

Image read_nifti(const fs::path& path) {
  require_readable(path);
  nifti_set_debug_level(0);
  // The header alone first: its dimensions are checked before nifticlib allocates the data.
  std::unique_ptr<nifti_image, NiftiDeleter> nim(nifti_image_read(path.c_str(), 0));
  if (!nim) fail_input("{}: not a readable NIfTI file", path.string());
  for (int d = 1; d <= 7; ++d)
    if (nim->dim[d] < 0 || (d <= nim->dim[0] && nim->dim[d] < 1))
      fail_input("{}: dim[{}] = {}, expected >= 1", path.string(), d, nim->dim[d]);
  if (nim->nt > 1)
    fail_input("{}: {} time points (dim[4]); expected one volume (vectors go in dim[5])",
               path.string(), nim->nt);
  if (nim->nv > 1 || nim->nw > 1)
    fail_input("{}: dimensions 6 and 7 are not supported", path.string());
  auto t = kNiftiTypes.find(nim->datatype);
  if (t == kNiftiTypes.end())
    fail_input("{}: NIfTI datatype {} is not supported", path.string(), nim->datatype);
  check_image_size(
      path,
      {static_cast<double>(nim->nx), static_cast<double>(std::max<int64_t>(nim->ny, 1)),
       static_cast<double>(std::max<int64_t>(nim->nz, 1))},
      static_cast<double>(std::max<int64_t>(nim->nu, 1)));
  {
    const double data_bytes = static_cast<double>(nim->nvox) * nim->nbyper;
    const double stored = static_cast<double>(file_bytes(path));
    if (extension(path) == ".nii.gz")
      check_inflation(path, "the voxel data", data_bytes, stored);
    else if (data_bytes + static_cast<double>(nim->iname_offset) > stored)
      fail_input("{}: {} bytes, too short for the {:.0f} bytes of voxel data its header claims",
                 path.string(), stored, data_bytes);
  }
  if (nifti_image_load(nim.get()) != 0 || !nim->data)
    fail_input("{}: the NIfTI voxel data cannot be read", path.string());

  double scale = units::mm;
  switch (nim->xyz_units) {
    case NIFTI_UNITS_METER:
      scale = units::m;
      break;
    case NIFTI_UNITS_MICRON:
      scale = 1e-6;
      break;
    default:
      break;  // mm, or unknown (taken as mm)
  }
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  const nifti_dmat44* xform = nim->sform_code > 0   ? &nim->sto_xyz
                              : nim->qform_code > 0 ? &nim->qto_xyz
                                                    : nullptr;
  if (xform) {
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) M(r, c) = xform->m[r][c];
  } else {  // ANALYZE-style: no orientation, spacing only
    M.diagonal().head<3>() << nim->dx, nim->dy, nim->dz;
  }
  const Eigen::Matrix3d A = kRasToLps * M.topLeftCorner<3, 3>() * scale;

  Image img;
  img.size = {static_cast<int>(nim->nx), static_cast<int>(std::max<int64_t>(nim->ny, 1)),
              static_cast<int>(std::max<int64_t>(nim->nz, 1))};
  img.components = static_cast<int>(std::max<int64_t>(nim->nu, 1));
  img.pixel = t->second;
  for (int a = 0; a < 3; ++a) {
    img.spacing[a] = A.col(a).norm();
    img.direction.col(a) = A.col(a) / img.spacing[a];
  }
  img.origin = kRasToLps * M.topRightCorner<3, 1>() * scale;
  check_geometry(img, path);

  // NIfTI stores components as the slowest dimension (dim[5]); interleave them.
  const std::size_t nvox = img.voxels();
  std::vector<float> planar =
      decode(static_cast<const unsigned char*>(nim->data), nvox * img.components, img.pixel);
  const bool scaled = nim->scl_slope != 0 && !(nim->scl_slope == 1 && nim->scl_inter == 0);
  img.data.resize(planar.size());
  for (int c = 0; c < img.components; ++c)
    for (std::size_t v = 0; v < nvox; ++v) {
      float x = planar[c * nvox + v];
      if (scaled) x = static_cast<float>(x * nim->scl_slope + nim->scl_inter);
      img.data[v * img.components + c] = x;
    }
  return img;
}

void write_nifti(const fs::path& path, const Image& img) {
  int datatype = DT_FLOAT32;
  for (const auto& [code, t] : kNiftiTypes)
    if (t == img.pixel) datatype = code;
  const int64_t dims[8] = {
      img.components > 1 ? 5 : 3, img.size[0], img.size[1], img.size[2], 1, img.components, 1, 1};
  nifti_set_debug_level(0);
  std::unique_ptr<nifti_image, NiftiDeleter> nim(nifti_make_new_nim(dims, datatype, 1));
  if (!nim) fail_runtime("{}: cannot create a NIfTI image", path.string());

  const Eigen::Matrix3d A = kRasToLps * img.direction * img.spacing.asDiagonal() / units::mm;
  const Eigen::Vector3d t = kRasToLps * img.origin / units::mm;
  nifti_dmat44 R;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) R.m[r][c] = r < 3 ? (c < 3 ? A(r, c) : t[r]) : (c == 3 ? 1 : 0);
  nim->sto_xyz = R;
  nim->sform_code = NIFTI_XFORM_SCANNER_ANAT;
  nim->qform_code = NIFTI_XFORM_SCANNER_ANAT;
  double dx, dy, dz;
  nifti_dmat44_to_quatern(R, &nim->quatern_b, &nim->quatern_c, &nim->quatern_d, &nim->qoffset_x,
                          &nim->qoffset_y, &nim->qoffset_z, &dx, &dy, &dz, &nim->qfac);
  nim->qto_xyz =
      nifti_quatern_to_dmat44(nim->quatern_b, nim->quatern_c, nim->quatern_d, nim->qoffset_x,
                              nim->qoffset_y, nim->qoffset_z, dx, dy, dz, nim->qfac);
  nim->dx = nim->pixdim[1] = dx;
  nim->dy = nim->pixdim[2] = dy;
  nim->dz = nim->pixdim[3] = dz;
  nim->xyz_units = NIFTI_UNITS_MM;
  if (img.components == 3) nim->intent_code = NIFTI_INTENT_VECTOR;

  const std::size_t nvox = img.voxels();
  std::vector<float> planar(img.data.size());
  for (int c = 0; c < img.components; ++c)
    for (std::size_t v = 0; v < nvox; ++v) planar[c * nvox + v] = img.data[v * img.components + c];
  const auto raw = encode(planar, img.pixel);
  std::memcpy(nim->data, raw.data(), raw.size());

  if (nifti_set_filenames(nim.get(), path.c_str(), 0, 1) != 0)
    fail_runtime("{}: not a valid NIfTI file name", path.string());
  nim->nifti_type = NIFTI_FTYPE_NIFTI1_1;
  nifti_image_write(nim.get());
  std::error_code ec;
  if (!fs::exists(path, ec)) fail_runtime("{}: NIfTI write failed", path.string());
}

}  // namespace

Image read_image(const fs::path& path) {
  const std::string ext = extension(path);
  Image img;
  if (ext == ".mha" || ext == ".mhd")
    img = read_metaimage(path);
  else if (ext == ".nii" || ext == ".nii.gz")
    img = read_nifti(path);
  else
    fail_input("{}: unknown image format '{}', expected .mha, .mhd, .nii or .nii.gz", path.string(),
               ext);
  return img;
}

void write_image(const fs::path& path, const Image& img) {
  if (img.data.size() != img.voxels() * img.components)
    fail_runtime("{}: image data has {} values, expected {}", path.string(), img.data.size(),
                 img.voxels() * img.components);
  const std::string ext = extension(path);
  if (ext == ".mha")
    write_metaimage(path, img);
  else if (ext == ".nii" || ext == ".nii.gz")
    write_nifti(path, img);
  else
    fail_runtime("{}: cannot write images as '{}', use .mha, .nii or .nii.gz", path.string(), ext);
}

}  // namespace heart::io
