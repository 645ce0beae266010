#include "core/camera/camera_profile.hpp"

#include <algorithm>
#include <cstring>
#include <initializer_list>

#include "core/common/error.hpp"
#include "core/common/json.hpp"
#include "core/common/sky_frame.hpp"
#include "core/common/srgb.hpp"

namespace aerial {
namespace {

using Kind = JsonValue::Kind;

// Messages: "<origin>: <key>: <what>" (the key as a dotted path, "geometry.kind").
class Reader {
 public:
  explicit Reader(const std::string& origin) : origin_(origin) {}

  template <typename... Parts>
  [[noreturn]] void error(const std::string& key, const Parts&... parts) const {
    fail(ErrorKind::Parse, origin_, ": ", key, ": ", parts...);
  }

  void expect(const JsonValue& v, Kind kind, const std::string& key) const {
    if (v.kind != kind)
      error(key, "expected ", json_kind_name(kind), ", found ", json_kind_name(v.kind), " (line ",
            v.line, ")");
  }

  // Unknown keys are refused, naming them (a misspelt key would otherwise be a silent default).
  void only_keys(const JsonValue& object, const std::string& path,
                 std::initializer_list<const char*> allowed) const {
    for (const auto& m : object.members) {
      bool known = false;
      for (const char* a : allowed) known = known || m.first == a;
      if (!known) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        error(path.empty() ? m.first : path + "." + m.first, "unknown key (line ", m.second.line,
              "); expected one of: ", list);
      }
    }
  }

  double number(const JsonValue& v, const std::string& key) const {
    expect(v, Kind::Number, key);
    return v.number;
  }

  int integer(const JsonValue& v, const std::string& key, int lo, int hi) const {
    const double d = number(v, key);
    if (d != std::floor(d) || d < lo || d > hi)
      error(key, "= ", d, ": expected an integer in [", lo, ", ", hi, "]");
    return static_cast<int>(d);
  }

  std::vector<double> numbers(const JsonValue& v, const std::string& key, std::size_t min_count,
                              std::size_t max_count) const {
    expect(v, Kind::Array, key);
    if (v.items.size() < min_count || v.items.size() > max_count) {
      if (min_count == max_count) error(key, v.items.size(), " values: expected ", min_count);
      error(key, v.items.size(), " values: expected ", min_count, " to ", max_count);
    }
    std::vector<double> out;
    out.reserve(v.items.size());
    for (std::size_t i = 0; i < v.items.size(); ++i)
      out.push_back(number(v.items[i], key + "[" + std::to_string(i) + "]"));
    return out;
  }

 private:
  const std::string& origin_;
};

struct KindName {
  ProjectionKind kind;
  const char* name;
};
// The CLI's and aerial_projection_kind_from_name's names.
constexpr KindName kProjectionKinds[] = {
    {ProjectionKind::FisheyeEquidistant, "fisheye-equidistant"},
    {ProjectionKind::FisheyeEquisolid, "fisheye-equisolid"},
    {ProjectionKind::Equirectangular, "equirectangular"},
    {ProjectionKind::KannalaBrandt, "kannala-brandt"},
    {ProjectionKind::FisheyePolynomial, "fisheye-polynomial"},
    {ProjectionKind::Pinhole, "pinhole"}};

// The rotation matrix (row-major) of the unit quaternion w + xi + yj + zk.
std::array<double, 9> matrix_from_quaternion(double w, double x, double y, double z) {
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

void read_response(const Reader& r, const JsonValue& v, CameraProfile* p) {
  r.expect(v, Kind::Object, "response");
  const JsonValue* kind = v.find("kind");
  if (!kind) r.error("response.kind", "missing (linear, srgb, gamma or table)");
  r.expect(*kind, Kind::String, "response.kind");
  p->has_response = true;
  const std::string& k = kind->string;
  if (k == "linear" || k == "srgb") {
    r.only_keys(v, "response", {"kind"});
    p->response_kind = k == "linear" ? ResponseKind::Linear : ResponseKind::Srgb;
  } else if (k == "gamma") {
    r.only_keys(v, "response", {"kind", "exponent"});
    const JsonValue* e = v.find("exponent");
    if (!e) r.error("response.exponent", "missing (linear = code^exponent)");
    p->response_kind = ResponseKind::Gamma;
    p->response_exponent = r.number(*e, "response.exponent");
    if (!(p->response_exponent >= 0.05 && p->response_exponent <= 20))
      r.error("response.exponent", "= ", p->response_exponent, ": expected in [0.05, 20]");
  } else if (k == "table") {
    r.only_keys(v, "response", {"kind", "inverse"});
    const JsonValue* inv = v.find("inverse");
    if (!inv) r.error("response.inverse", "missing (three arrays: red, green, blue)");
    r.expect(*inv, Kind::Array, "response.inverse");
    if (inv->items.size() != 3)
      r.error("response.inverse", inv->items.size(), " channels: expected 3 (red, green, blue)");
    p->response_kind = ResponseKind::Table;
    for (int c = 0; c < 3; ++c) {
      const std::string key = "response.inverse[" + std::to_string(c) + "]";
      p->response[c] = r.numbers(inv->items[c], key, 2, kCameraProfileMaxTable);
      if (c > 0 && p->response[c].size() != p->response[0].size())
        r.error(key, p->response[c].size(), " samples: expected ", p->response[0].size(),
                " as in response.inverse[0]");
      const std::vector<double>& t = p->response[c];
      for (std::size_t i = 0; i < t.size(); ++i) {
        if (!(t[i] >= 0))
          r.error(key + "[" + std::to_string(i) + "]", "= ", t[i], ": expected >= 0");
        if (i > 0 && t[i] < t[i - 1])
          r.error(key + "[" + std::to_string(i) + "]", "= ", t[i], " < the entry before it (",
                  t[i - 1], "): the inverse response must be non-decreasing");
      }
      // normalised to 1 at the last entry; 1e-6 allows the rounding of a file written with
      // seven significant digits
      if (std::fabs(t.back() - 1.0) > 1e-6)
        r.error(key + "[" + std::to_string(t.size() - 1) + "]", "= ", t.back(),
                ": the last entry must be 1 (the table is normalised to full scale)");
    }
  } else {
    r.error("response.kind", "\"", k, "\": expected linear, srgb, gamma or table");
  }
}

void read_vignetting(const Reader& r, const JsonValue& v, CameraProfile* p) {
  r.expect(v, Kind::Object, "vignetting");
  r.only_keys(v, "vignetting", {"center_px", "radius_px", "coefficients"});
  for (const char* k : {"center_px", "radius_px", "coefficients"})
    if (!v.find(k)) r.error(std::string("vignetting.") + k, "missing");
  const auto c = r.numbers(*v.find("center_px"), "vignetting.center_px", 2, 2);
  p->vignetting_center_px = {c[0], c[1]};
  p->vignetting_radius_px = r.number(*v.find("radius_px"), "vignetting.radius_px");
  if (!(p->vignetting_radius_px > 0))
    r.error("vignetting.radius_px", "= ", p->vignetting_radius_px, ": expected > 0");
  const auto a = r.numbers(*v.find("coefficients"), "vignetting.coefficients", 1, 3);
  p->vignetting_coefficients = {0, 0, 0};
  for (std::size_t i = 0; i < a.size(); ++i) p->vignetting_coefficients[i] = a[i];
  // the gain must stay positive over the radius it is given for (ρ ≤ 1)
  for (int k = 0; k <= 100; ++k) {
    const double rho2 = (k / 100.0) * (k / 100.0);
    const auto& q = p->vignetting_coefficients;
    const double g = 1 + rho2 * (q[0] + rho2 * (q[1] + rho2 * q[2]));
    if (!(g > 0))
      r.error("vignetting.coefficients", "the gain 1 + a2ρ² + a4ρ⁴ + a6ρ⁶ is ", g,
              " at ρ = ", k / 100.0, ": it must stay > 0 for ρ ≤ 1");
  }
  p->has_vignetting = true;
}

void read_geometry(const Reader& r, const JsonValue& v, CameraProfile* p) {
  r.expect(v, Kind::Object, "geometry");
  r.only_keys(v, "geometry",
              {"kind", "width", "height", "fov_rad", "north_rad", "camera_matrix", "distortion",
               "rotation", "rotation_quaternion", "center_offset_px", "principal_point_px",
               "radius_px", "radial_polynomial", "mirrored"});
  Projection g;
  const JsonValue* kind = v.find("kind");
  if (!kind) r.error("geometry.kind", "missing");
  r.expect(*kind, Kind::String, "geometry.kind");
  bool found = false;
  for (const auto& k : kProjectionKinds)
    if (kind->string == k.name) {
      g.kind = k.kind;
      found = true;
    }
  if (!found)
    r.error("geometry.kind", "\"", kind->string,
            "\": expected fisheye-equidistant, fisheye-equisolid, equirectangular, "
            "kannala-brandt, fisheye-polynomial or pinhole");
  for (const char* k : {"width", "height"})
    if (!v.find(k)) r.error(std::string("geometry.") + k, "missing (the frame size, pixels)");
  g.width = r.integer(*v.find("width"), "geometry.width", 1, 1 << 16);
  g.height = r.integer(*v.find("height"), "geometry.height", 1, 1 << 16);
  if (const JsonValue* f = v.find("fov_rad")) g.fov_rad = r.number(*f, "geometry.fov_rad");
  if (const JsonValue* n = v.find("north_rad")) g.north_rad = r.number(*n, "geometry.north_rad");
  if (const JsonValue* k = v.find("camera_matrix")) {
    const auto m = r.numbers(*k, "geometry.camera_matrix", 9, 9);
    std::copy(m.begin(), m.end(), g.camera_matrix.begin());
  }
  if (const JsonValue* d = v.find("distortion")) {
    const auto m = r.numbers(*d, "geometry.distortion", 1, 4);
    std::copy(m.begin(), m.end(), g.distortion.begin());
  }
  const JsonValue* rot = v.find("rotation");
  const JsonValue* quat = v.find("rotation_quaternion");
  if (rot && quat) r.error("geometry.rotation", "give rotation or rotation_quaternion, not both");
  if (rot) {
    // nine numbers row-major, or three rows of three
    std::vector<double> m;
    if (rot->kind == Kind::Array && rot->items.size() == 3 && rot->items[0].kind == Kind::Array) {
      for (int i = 0; i < 3; ++i) {
        const auto row =
            r.numbers(rot->items[i], "geometry.rotation[" + std::to_string(i) + "]", 3, 3);
        m.insert(m.end(), row.begin(), row.end());
      }
    } else {
      m = r.numbers(*rot, "geometry.rotation", 9, 9);
    }
    std::copy(m.begin(), m.end(), g.rotation.begin());
  }
  if (quat) {
    const auto q = r.numbers(*quat, "geometry.rotation_quaternion", 4, 4);  // w, x, y, z
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(std::fabs(n - 1) <= 1e-6))
      r.error("geometry.rotation_quaternion", "norm ", n,
              ": expected a unit quaternion (w, x, y, z)");
    g.rotation = matrix_from_quaternion(q[0], q[1], q[2], q[3]);
  }
  const JsonValue* off = v.find("center_offset_px");
  const JsonValue* pp = v.find("principal_point_px");
  if (off && pp)
    r.error("geometry.principal_point_px", "give principal_point_px or center_offset_px, not both");
  if (off) {
    const auto o = r.numbers(*off, "geometry.center_offset_px", 2, 2);
    g.center_offset_px = {o[0], o[1]};
  }
  if (pp) {
    const auto o = r.numbers(*pp, "geometry.principal_point_px", 2, 2);
    g.center_offset_px = {o[0] - g.width / 2.0, o[1] - g.height / 2.0};
  }
  if (const JsonValue* rad = v.find("radius_px"))
    g.radius_px = r.number(*rad, "geometry.radius_px");
  if (const JsonValue* poly = v.find("radial_polynomial")) {
    const auto c = r.numbers(*poly, "geometry.radial_polynomial", 1, kRadialPolynomialTerms);
    g.radial_polynomial = {};
    std::copy(c.begin(), c.end(), g.radial_polynomial.begin());
  }
  if (const JsonValue* m = v.find("mirrored")) {
    r.expect(*m, Kind::Bool, "geometry.mirrored");
    g.mirrored = m->boolean;
  }
  try {
    validate_projection(g);
  } catch (const Error& e) {
    r.error("geometry", e.what());
  }
  p->geometry = g;
  p->has_geometry = true;
}

void read_exposure(const Reader& r, const JsonValue& v, CameraProfile* p) {
  r.expect(v, Kind::Object, "exposure");
  r.only_keys(v, "exposure", {"time_s", "iso", "f_number"});
  auto positive = [&](const char* key, double* out) {
    if (const JsonValue* x = v.find(key)) {
      *out = r.number(*x, std::string("exposure.") + key);
      if (!(*out > 0)) r.error(std::string("exposure.") + key, "= ", *out, ": expected > 0");
    }
  };
  positive("time_s", &p->exposure_time_s);
  positive("iso", &p->exposure_iso);
  positive("f_number", &p->exposure_f_number);
  p->has_exposure = true;
}

}  // namespace

double profile_linear(const CameraProfile& p, int channel, double v) {
  const double b = p.black_level;
  const double u = std::max(v - b, 0.0) / (1.0 - b);
  if (!p.has_response) return u;
  switch (p.response_kind) {
    case ResponseKind::Linear:
      return u;
    case ResponseKind::Srgb:
      return srgb_decode(u);
    case ResponseKind::Gamma:
      return std::pow(u, p.response_exponent);
    case ResponseKind::Table: {
      const std::vector<double>& t = p.response[channel];
      const double x = std::min(u, 1.0) * static_cast<double>(t.size() - 1);
      const std::size_t i = std::min(static_cast<std::size_t>(x), t.size() - 2);
      const double f = x - static_cast<double>(i);
      return t[i] + f * (t[i + 1] - t[i]);
    }
  }
  return u;
}

void finish_camera_profile(CameraProfile* p, const std::string& origin) {
  const Reader r(origin);
  if (!(p->black_level >= 0 && p->black_level < 1))
    r.error("black_level", "= ", p->black_level, ": expected in [0, 1)");
  if (!(p->saturation_level > p->black_level && p->saturation_level <= 2))
    r.error("saturation_level", "= ", p->saturation_level,
            ": expected above black_level and at most 2 (normalised code values)");
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 256; ++k) p->code_to_linear[c][k] = profile_linear(*p, c, k / 255.0);
}

namespace {

CameraProfile profile_from_json(const JsonValue& doc, const std::string& origin) {
  const Reader r(origin);
  r.expect(doc, Kind::Object, "(top level)");
  CameraProfile p;
  const JsonValue* version = doc.find("aerial_camera_profile");
  if (!version)
    r.error("aerial_camera_profile",
            "missing: the file must start with the format version, "
            "{\"aerial_camera_profile\": ",
            kCameraProfileVersion, ", ...}");
  const double ver = r.number(*version, "aerial_camera_profile");
  if (ver != std::floor(ver) || ver < 1)
    r.error("aerial_camera_profile", "= ", ver, ": expected a positive integer version");
  if (ver > kCameraProfileVersion)
    r.error("aerial_camera_profile", "= ", ver,
            ": written for a newer aerial (this library reads "
            "versions 1 to ",
            kCameraProfileVersion, ")");
  p.version = static_cast<int>(ver);
  r.only_keys(doc, "",
              {"aerial_camera_profile", "name", "sensitivity", "response", "black_level",
               "saturation_level", "vignetting", "geometry", "exposure"});
  if (const JsonValue* n = doc.find("name")) {
    r.expect(*n, Kind::String, "name");
    p.name = n->string;
  }
  if (const JsonValue* s = doc.find("sensitivity")) {
    r.expect(*s, Kind::String, "sensitivity");
    if (s->string.empty() || s->string.size() > 63)
      r.error("sensitivity", "\"", s->string, "\": expected a built-in camera name");
    p.sensitivity = s->string;
  }
  if (const JsonValue* v = doc.find("response")) read_response(r, *v, &p);
  if (const JsonValue* v = doc.find("black_level")) p.black_level = r.number(*v, "black_level");
  if (const JsonValue* v = doc.find("saturation_level")) {
    p.saturation_level = r.number(*v, "saturation_level");
    p.has_saturation_level = true;
  }
  if (const JsonValue* v = doc.find("vignetting")) read_vignetting(r, *v, &p);
  if (const JsonValue* v = doc.find("geometry")) read_geometry(r, *v, &p);
  if (const JsonValue* v = doc.find("exposure")) read_exposure(r, *v, &p);
  finish_camera_profile(&p, origin);
  return p;
}

}  // namespace

CameraProfile parse_camera_profile(const std::string& json_text, const std::string& origin) {
  return profile_from_json(json_parse(json_text, origin), origin);
}

CameraProfile load_camera_profile(const std::string& path) {
  return profile_from_json(json_read_file(path), path);  // bounded; Io / Parse naming the path
}

bool profile_linear_rgb(const CameraProfile& p, const ImageView& f, int x, int y,
                        std::array<double, 3>* rgb, std::array<double, 3>* step_rgb) {
  const double gain = vignetting_gain(p, x, y);
  if (!(gain > 0)) return false;
  const double inv_gain = 1.0 / gain;
  if (!is_float(f.format)) {
    int code[3];
    read_codes(f, x, y, code);
    for (int c = 0; c < 3; ++c) {
      const auto& t = p.code_to_linear[c];
      (*rgb)[c] = t[code[c]] * inv_gain;
      if (step_rgb) {
        const int lo = std::max(code[c] - 1, 0), hi = std::min(code[c] + 1, 255);
        (*step_rgb)[c] = (t[hi] - t[lo]) / (hi - lo) * inv_gain;
      }
    }
    return true;  // the 8-bit clipping test is the sampler's (saturation code)
  }
  const float* px = f.row<float>(y) + static_cast<std::ptrdiff_t>(x) * channel_count(f.format);
  for (int c = 0; c < 3; ++c) {
    const double v = f.format == PixelFormat::R32F ? px[0] : px[c];
    if (p.has_saturation_level && !(v < p.saturation_level)) return false;
    (*rgb)[c] = profile_linear(p, c, v) * inv_gain;
    if (step_rgb) (*step_rgb)[c] = 0;
  }
  return true;
}

}  // namespace aerial
