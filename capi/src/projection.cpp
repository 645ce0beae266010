// C ABI: camera projections of sky frames (shims over core/camera).
#include "core/camera/projection.hpp"

#include <cmath>
#include <cstring>

#include "capi/src/projection_convert.hpp"
#include "core/camera/calibration.hpp"
#include "core/common/bounded_file.hpp"
#include "core/common/validate.hpp"

namespace aerial::capi {

static_assert(AERIAL_PROJECTION_KIND_FISHEYE_EQUIDISTANT ==
              static_cast<int>(ProjectionKind::FisheyeEquidistant));
static_assert(AERIAL_PROJECTION_KIND_FISHEYE_EQUISOLID ==
              static_cast<int>(ProjectionKind::FisheyeEquisolid));
static_assert(AERIAL_PROJECTION_KIND_EQUIRECTANGULAR ==
              static_cast<int>(ProjectionKind::Equirectangular));
static_assert(AERIAL_PROJECTION_KIND_KANNALA_BRANDT ==
              static_cast<int>(ProjectionKind::KannalaBrandt));
static_assert(AERIAL_PROJECTION_KIND_FISHEYE_POLYNOMIAL ==
              static_cast<int>(ProjectionKind::FisheyePolynomial));
static_assert(AERIAL_PROJECTION_KIND_PINHOLE == static_cast<int>(ProjectionKind::Pinhole));
static_assert(kRadialPolynomialTerms == 6);

namespace {
struct KindName {
  int32_t kind;
  const char* name;
};
constexpr KindName kKinds[] = {{AERIAL_PROJECTION_KIND_FISHEYE_EQUIDISTANT, "fisheye-equidistant"},
                               {AERIAL_PROJECTION_KIND_FISHEYE_EQUISOLID, "fisheye-equisolid"},
                               {AERIAL_PROJECTION_KIND_EQUIRECTANGULAR, "equirectangular"},
                               {AERIAL_PROJECTION_KIND_KANNALA_BRANDT, "kannala-brandt"},
                               {AERIAL_PROJECTION_KIND_FISHEYE_POLYNOMIAL, "fisheye-polynomial"},
                               {AERIAL_PROJECTION_KIND_PINHOLE, "pinhole"}};
}  // namespace

aerial_projection projection_defaults() {
  aerial_projection p;
  std::memset(&p, 0, sizeof p);
  p.struct_size = sizeof p;
  const Projection c;  // core's defaults are the ABI's
  p.kind = static_cast<int32_t>(c.kind);
  p.width = c.width;
  p.height = c.height;
  p.fov_rad = c.fov_rad;
  p.north_rad = c.north_rad;
  for (int i = 0; i < 9; ++i) p.camera_matrix[i] = c.camera_matrix[i];
  for (int i = 0; i < 4; ++i) p.distortion[i] = c.distortion[i];
  for (int i = 0; i < 9; ++i) p.rotation[i] = c.rotation[i];
  for (int i = 0; i < 2; ++i) p.center_offset_px[i] = c.center_offset_px[i];
  p.radius_px = c.radius_px;
  for (int i = 0; i < kRadialPolynomialTerms; ++i) p.radial_polynomial[i] = c.radial_polynomial[i];
  p.mirrored = c.mirrored ? 1 : 0;
  return p;
}

Projection to_core_projection(const aerial_projection* cp, const char* name) {
  check_struct(cp, name);
  const aerial_projection p = read_struct(cp, projection_defaults());
  if (p.kind < 0 || p.kind > 5)
    fail(ErrorKind::InvalidArgument, name, "->kind = ", p.kind,
         ": expected an aerial_projection_kind (0..5)");
  if (p.mirrored != 0 && p.mirrored != 1)
    fail(ErrorKind::InvalidArgument, name, "->mirrored = ", p.mirrored, ": expected 0 or 1");
  Projection out;
  out.kind = static_cast<ProjectionKind>(p.kind);
  out.width = p.width;
  out.height = p.height;
  out.fov_rad = p.fov_rad;
  out.north_rad = p.north_rad;
  for (int i = 0; i < 9; ++i) out.camera_matrix[i] = p.camera_matrix[i];
  for (int i = 0; i < 4; ++i) out.distortion[i] = p.distortion[i];
  for (int i = 0; i < 9; ++i) out.rotation[i] = p.rotation[i];
  for (int i = 0; i < 2; ++i) out.center_offset_px[i] = p.center_offset_px[i];
  out.radius_px = p.radius_px;
  for (int i = 0; i < kRadialPolynomialTerms; ++i)
    out.radial_polynomial[i] = p.radial_polynomial[i];
  out.mirrored = p.mirrored != 0;
  validate_projection(out);
  return out;
}

aerial_projection from_core_projection(const Projection& c) {
  aerial_projection p = projection_defaults();
  p.kind = static_cast<int32_t>(c.kind);
  p.width = c.width;
  p.height = c.height;
  p.fov_rad = c.fov_rad;
  p.north_rad = c.north_rad;
  for (int i = 0; i < 9; ++i) p.camera_matrix[i] = c.camera_matrix[i];
  for (int i = 0; i < 4; ++i) p.distortion[i] = c.distortion[i];
  for (int i = 0; i < 9; ++i) p.rotation[i] = c.rotation[i];
  for (int i = 0; i < 2; ++i) p.center_offset_px[i] = c.center_offset_px[i];
  p.radius_px = c.radius_px;
  for (int i = 0; i < kRadialPolynomialTerms; ++i) p.radial_polynomial[i] = c.radial_polynomial[i];
  p.mirrored = c.mirrored ? 1 : 0;
  return p;
}

}  // namespace aerial::capi

using namespace aerial;
using namespace aerial::capi;

extern "C" {

aerial_status aerial_projection_kind_from_name(const char* name, int32_t* kind) {
  AERIAL_TRY
  check_not_null(name, "name");
  check_not_null(kind, "kind");
  for (const auto& k : kKinds)
    if (std::strcmp(name, k.name) == 0) {
      *kind = k.kind;
      return AERIAL_OK;
    }
  fail(ErrorKind::NotFound, "projection name '", excerpt(name),
       "': expected fisheye-equidistant, fisheye-equisolid, equirectangular, kannala-brandt, "
       "fisheye-polynomial or pinhole");
  AERIAL_CATCH
}

const char* aerial_projection_kind_name(int32_t kind) {
  for (const auto& k : kKinds)
    if (k.kind == kind) return k.name;
  return nullptr;
}

aerial_status aerial_projection_defaults(aerial_projection* projection) {
  AERIAL_TRY
  check_not_null(projection, "projection");
  *projection = projection_defaults();
  AERIAL_CATCH
}

aerial_status aerial_projection_load_calibration(aerial_projection* projection, const char* path) {
  AERIAL_TRY
  check_struct(projection, "projection");
  check_not_null(path, "path");
  aerial_projection p = read_struct(projection, projection_defaults());
  Projection core;
  core.width = p.width;
  core.height = p.height;
  load_kannala_brandt_calibration(path, &core);
  for (int i = 0; i < 9; ++i) p.camera_matrix[i] = core.camera_matrix[i];
  for (int i = 0; i < 4; ++i) p.distortion[i] = core.distortion[i];
  p.kind = AERIAL_PROJECTION_KIND_KANNALA_BRANDT;
  p.width = core.width;
  p.height = core.height;
  const uint32_t size = projection->struct_size;
  std::memcpy(projection, &p, size < sizeof p ? size : sizeof p);
  projection->struct_size = size;
  AERIAL_CATCH
}

aerial_status aerial_projection_pixel_to_direction(const aerial_projection* projection, double x,
                                                   double y, aerial_direction* direction,
                                                   int32_t* valid) {
  AERIAL_TRY
  check_not_null(direction, "direction");
  check_not_null(valid, "valid");
  require_finite(x, "x");
  require_finite(y, "y");
  const Projector projector(to_core_projection(projection, "projection"));
  Direction d;
  *valid = projector.pixel_to_direction(x, y, &d) ? 1 : 0;
  if (*valid) {
    direction->zenith_rad = d.zenith_rad;
    direction->azimuth_rad = d.azimuth_rad;
  }
  AERIAL_CATCH
}

aerial_status aerial_projection_direction_to_pixel(const aerial_projection* projection,
                                                   aerial_direction direction, double* x, double* y,
                                                   int32_t* valid) {
  AERIAL_TRY
  check_not_null(x, "x");
  check_not_null(y, "y");
  check_not_null(valid, "valid");
  require_finite(direction.zenith_rad, "direction.zenith_rad");
  require_finite(direction.azimuth_rad, "direction.azimuth_rad");
  const Projector projector(to_core_projection(projection, "projection"));
  double px, py;
  *valid =
      projector.direction_to_pixel({direction.zenith_rad, direction.azimuth_rad}, &px, &py) ? 1 : 0;
  if (*valid) *x = px, *y = py;
  AERIAL_CATCH
}

}  // extern "C"
