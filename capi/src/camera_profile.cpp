// C ABI: camera profiles (shims over core/camera/camera_profile).
#include <cmath>
#include <cstring>
#include <new>
#include <string>

#include "capi/src/camera_profile_convert.hpp"
#include "capi/src/firewall.hpp"
#include "capi/src/projection_convert.hpp"
#include "core/common/json.hpp"
#include "core/common/sky_frame.hpp"

using namespace aerial;
using namespace aerial::capi;

namespace {

static_assert(AERIAL_RESPONSE_KIND_LINEAR == static_cast<int>(ResponseKind::Linear));
static_assert(AERIAL_RESPONSE_KIND_SRGB == static_cast<int>(ResponseKind::Srgb));
static_assert(AERIAL_RESPONSE_KIND_GAMMA == static_cast<int>(ResponseKind::Gamma));
static_assert(AERIAL_RESPONSE_KIND_TABLE == static_cast<int>(ResponseKind::Table));

const char* const kResponseKindNames[] = {"linear", "srgb", "gamma", "table"};  // by value

#define AERIAL_INFO_END(f) \
  (offsetof(aerial_camera_profile_info, f) + sizeof(aerial_camera_profile_info::f))
inline constexpr std::size_t kInfoFieldEnds[] = {
    AERIAL_INFO_END(struct_size),          AERIAL_INFO_END(version),
    AERIAL_INFO_END(has_response),         AERIAL_INFO_END(response_kind),
    AERIAL_INFO_END(response_exponent),    AERIAL_INFO_END(response_table_count),
    AERIAL_INFO_END(response_table_red),   AERIAL_INFO_END(response_table_green),
    AERIAL_INFO_END(response_table_blue),  AERIAL_INFO_END(black_level),
    AERIAL_INFO_END(saturation_level),     AERIAL_INFO_END(has_saturation_level),
    AERIAL_INFO_END(has_vignetting),       AERIAL_INFO_END(vignetting_center_px),
    AERIAL_INFO_END(vignetting_radius_px), AERIAL_INFO_END(vignetting_coefficients),
    AERIAL_INFO_END(has_geometry),         AERIAL_INFO_END(has_exposure),
    AERIAL_INFO_END(exposure_time_s),      AERIAL_INFO_END(exposure_iso),
    AERIAL_INFO_END(exposure_f_number)};
#undef AERIAL_INFO_END
static_assert(kInfoFieldEnds[std::size(kInfoFieldEnds) - 1] == sizeof(aerial_camera_profile_info),
              "kInfoFieldEnds must end with aerial_camera_profile_info's last field");

const CameraProfile& checked(const aerial_camera_profile* profile) {
  check_not_null(profile, "profile");
  return *profile->impl;
}

aerial_camera_profile* make_handle(CameraProfile&& p) {
  auto* h = new aerial_camera_profile;
  h->impl = std::make_shared<const CameraProfile>(std::move(p));
  return h;
}

}  // namespace

extern "C" {

const char* aerial_response_kind_name(int32_t response_kind) {
  return enum_name(kResponseKindNames, 4, response_kind);
}

aerial_status aerial_response_kind_from_name(const char* name, int32_t* response_kind) {
  AERIAL_TRY
  enum_from_name(kResponseKindNames, 4, name, response_kind, "response_kind");
  AERIAL_CATCH
}

aerial_status aerial_camera_profile_load(const aerial_context* context, const char* path,
                                         aerial_camera_profile** profile) {
  AERIAL_TRY(void) context;
  check_not_null(profile, "profile");
  *profile = nullptr;
  check_not_null(path, "path");
  *profile = make_handle(load_camera_profile(path));
  AERIAL_CATCH
}

aerial_status aerial_camera_profile_from_json(const char* text, int64_t length,
                                              aerial_camera_profile** profile) {
  AERIAL_TRY
  check_not_null(profile, "profile");
  *profile = nullptr;
  check_not_null(text, "text");
  if (length < 0 || static_cast<uint64_t>(length) > kJsonMaxBytes)
    fail(ErrorKind::InvalidArgument, "length = ", length, ": must be in [0, ", kJsonMaxBytes, "]");
  *profile = make_handle(
      parse_camera_profile(std::string(text, static_cast<std::size_t>(length)), "JSON text"));
  AERIAL_CATCH
}

aerial_status aerial_camera_profile_destroy(aerial_camera_profile* profile) {
  delete profile;
  return AERIAL_OK;
}

aerial_status aerial_camera_profile_describe(const aerial_camera_profile* profile,
                                             aerial_camera_profile_info* info) {
  AERIAL_TRY
  const CameraProfile& p = checked(profile);
  check_struct(info, "info");
  aerial_camera_profile_info o;
  std::memset(&o, 0, sizeof o);
  o.struct_size = sizeof o;
  o.version = p.version;
  o.has_response = p.has_response ? 1 : 0;
  o.response_kind = static_cast<int32_t>(p.has_response ? p.response_kind : ResponseKind::Linear);
  o.response_exponent = p.response_exponent;  // GAMMA's, else the profile's default
  if (p.has_response && p.response_kind == ResponseKind::Table) {
    o.response_table_count = static_cast<int64_t>(p.response[0].size());
    o.response_table_red = p.response[0].data();
    o.response_table_green = p.response[1].data();
    o.response_table_blue = p.response[2].data();
  }
  o.black_level = p.black_level;
  o.saturation_level = p.saturation_level;
  o.has_saturation_level = p.has_saturation_level ? 1 : 0;
  o.has_vignetting = p.has_vignetting ? 1 : 0;
  for (int i = 0; i < 2; ++i) o.vignetting_center_px[i] = p.vignetting_center_px[i];
  o.vignetting_radius_px = p.vignetting_radius_px;
  for (int i = 0; i < 3; ++i) o.vignetting_coefficients[i] = p.vignetting_coefficients[i];
  o.has_geometry = p.has_geometry ? 1 : 0;
  o.has_exposure = p.has_exposure ? 1 : 0;
  o.exposure_time_s = p.exposure_time_s;
  o.exposure_iso = p.exposure_iso;
  o.exposure_f_number = p.exposure_f_number;
  // whole fields inside the caller's struct_size
  const uint32_t size = info->struct_size;
  std::size_t n = 0;
  for (std::size_t end : kInfoFieldEnds)
    if (end <= size) n = end;
  std::memcpy(info, &o, n);
  info->struct_size = size;
  AERIAL_CATCH
}

aerial_status aerial_camera_profile_name(const aerial_camera_profile* profile, char* buffer,
                                         int32_t capacity) {
  AERIAL_TRY
  return copy_string(checked(profile).name, buffer, capacity, "buffer");
  AERIAL_CATCH
}

aerial_status aerial_camera_profile_sensitivity(const aerial_camera_profile* profile, char* buffer,
                                                int32_t capacity) {
  AERIAL_TRY
  return copy_string(checked(profile).sensitivity, buffer, capacity, "buffer");
  AERIAL_CATCH
}

aerial_status aerial_camera_profile_projection(const aerial_camera_profile* profile,
                                               aerial_projection* projection) {
  AERIAL_TRY
  const CameraProfile& p = checked(profile);
  check_struct(projection, "projection");
  if (!p.has_geometry) fail(ErrorKind::NoData, "profile has no geometry");
  const aerial_projection out = from_core_projection(p.geometry);
  const uint32_t size = projection->struct_size;
  std::memcpy(projection, &out, size);
  projection->struct_size = size;
  AERIAL_CATCH
}

aerial_status aerial_camera_profile_linear_rgb(const aerial_camera_profile* profile,
                                               const aerial_image_view* frame, int64_t x, int64_t y,
                                               double rgb[3], int32_t* clipped) {
  AERIAL_TRY
  const CameraProfile& p = checked(profile);
  const ImageView f = to_core_image(frame, "frame");
  check_sky_frame(f, "frame");
  check_not_null(rgb, "rgb");
  check_not_null(clipped, "clipped");
  if (x < 0 || x >= f.width)
    fail(ErrorKind::InvalidArgument, "x = ", x, ": outside [0, ", f.width, ")");
  if (y < 0 || y >= f.height)
    fail(ErrorKind::InvalidArgument, "y = ", y, ": outside [0, ", f.height, ")");
  const int xi = static_cast<int>(x), yi = static_cast<int>(y);
  std::array<double, 3> v{0, 0, 0};
  bool ok = true;
  int32_t clip = 0;
  if (!is_float(f.format)) {
    int code[3];
    read_codes(f, xi, yi, code);
    const double gain = vignetting_gain(p, xi, yi);
    for (int c = 0; c < 3; ++c) {
      v[c] = p.code_to_linear[c][code[c]] / gain;
      clip |= code[c] / 255.0 >= p.saturation_level ? 1 : 0;
    }
    ok = gain > 0;
  } else {
    ok = profile_linear_rgb(p, f, xi, yi, &v, nullptr);
    if (!ok && vignetting_gain(p, xi, yi) > 0) {
      clip = 1;
      const float* px =
          f.row<float>(yi) + static_cast<std::ptrdiff_t>(xi) * channel_count(f.format);
      for (int c = 0; c < 3; ++c) v[c] = profile_linear(p, c, px[c]) / vignetting_gain(p, xi, yi);
      ok = true;
    }
  }
  if (!ok)
    fail(ErrorKind::OutOfDomain, "pixel (", x, ", ", y,
         "): the profile's vignetting gain is not positive there");
  for (int c = 0; c < 3; ++c) rgb[c] = v[c];
  *clipped = clip;
  AERIAL_CATCH
}

}  // extern "C"
