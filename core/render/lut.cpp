#include "core/render/lut.hpp"

#include <Imath/half.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/atmosphere/optical_depth.hpp"
#include "core/atmosphere/scattering.hpp"
#include "core/common/error.hpp"
#include "core/common/validate.hpp"
#include "core/render/fast_exp.hpp"

namespace aerial {

void check_lut_desc(const LutDesc& d, const char* what) {
  const std::string w(what);
  const int layout = static_cast<int>(d.layout);
  if (layout < 0 || layout > 2)
    fail(ErrorKind::InvalidArgument, w, ".layout = ", layout,
         ": expected 0 (distance), 1 (distance-turbidity) or 2 (distance-elevation)");
  const int format = static_cast<int>(d.format);
  if (format < 0 || format > 1)
    fail(ErrorKind::InvalidArgument, w, ".texel_format = ", format,
         ": expected 0 (RGBA32F) or 1 (RGBA16F)");
  if (d.width < 2 || d.width > 16384)
    fail(ErrorKind::InvalidArgument, w, ".width = ", d.width, ": must be in [2, 16384]");
  if (d.layout != LutLayout::Distance && (d.height < 2 || d.height > 16384))
    fail(ErrorKind::InvalidArgument, w, ".height = ", d.height,
         ": a 2D layout needs a height in [2, 16384]");
  require_positive(d.max_distance_m, (w + ".max_distance_m").c_str());
  if (d.max_distance_m > 1e8)
    fail(ErrorKind::InvalidArgument, w, ".max_distance_m = ", d.max_distance_m, ": above 1e8 m");
  const int order = static_cast<int>(d.row_order);
  if (order < 0 || order > 1)
    fail(ErrorKind::InvalidArgument, w, ".row_order = ", order,
         ": expected 0 (top-down) or 1 (bottom-up)");
  if (d.layout == LutLayout::DistanceTurbidity) {
    require_finite(d.turbidity_min, (w + ".turbidity_min").c_str());
    require_finite(d.turbidity_max, (w + ".turbidity_max").c_str());
    if (d.turbidity_min < 1.0)
      fail(ErrorKind::OutOfDomain, w, ".turbidity_min = ", d.turbidity_min, ": must be >= 1");
    if (d.turbidity_max > kTurbidityMax || !(d.turbidity_max > d.turbidity_min))
      fail(ErrorKind::OutOfDomain, w, ".turbidity_max = ", d.turbidity_max,
           ": must be in (turbidity_min = ", d.turbidity_min, ", ", kTurbidityMax, "]");
  }
  if (d.layout == LutLayout::DistanceElevation) {
    const double h = M_PI / 2 + 1e-12;
    require_range(d.elevation_min_rad, -h, h, (w + ".elevation_min_rad").c_str());
    require_range(d.elevation_max_rad, -h, h, (w + ".elevation_max_rad").c_str());
    if (!(d.elevation_max_rad > d.elevation_min_rad))
      fail(ErrorKind::InvalidArgument, w, ".elevation_max_rad = ", d.elevation_max_rad,
           ": must exceed elevation_min_rad = ", d.elevation_min_rad);
  }
}

double elevation_warp(double alpha_rad) {
  const double a = std::fabs(alpha_rad) / (M_PI / 2);
  return std::copysign(std::sqrt(std::fmin(a, 1.0)), alpha_rad);
}

double elevation_unwarp(double w) { return std::copysign(w * w * (M_PI / 2), w); }

int lut_rows(const LutDesc& d) { return d.layout == LutLayout::Distance ? 1 : d.height; }

std::uint64_t lut_size_bytes(const LutDesc& d) {
  const std::uint64_t texel = d.format == TexelFormat::Rgba16f ? 8 : 16;
  return static_cast<std::uint64_t>(d.width) * static_cast<std::uint64_t>(lut_rows(d)) * texel;
}

double lut_column_distance_m(const LutDesc& d, double x) {
  const double u = std::clamp(x / (d.width - 1), 0.0, 1.0);
  return d.max_distance_m * u * u * u;
}

double lut_distance_column(const LutDesc& d, double distance_m) {
  const double r = std::clamp(distance_m / d.max_distance_m, 0.0, 1.0);
  return std::cbrt(r) * (d.width - 1);
}

double lut_row_parameter(const LutDesc& d, double y) {
  const int rows = lut_rows(d);
  const double v = rows > 1 ? std::clamp(y / (rows - 1), 0.0, 1.0) : 0.0;
  switch (d.layout) {
    case LutLayout::Distance:
      return 0.0;
    case LutLayout::DistanceTurbidity: {
      const double e = kLutTurbidityEpsilon;
      return d.turbidity_min +
             e * (std::pow(1.0 + (d.turbidity_max - d.turbidity_min) / e, v) - 1.0);
    }
    case LutLayout::DistanceElevation: {
      const double w0 = elevation_warp(d.elevation_min_rad),
                   w1 = elevation_warp(d.elevation_max_rad);
      return elevation_unwarp(w0 + (w1 - w0) * v);
    }
  }
  return 0.0;
}

double lut_parameter_row(const LutDesc& d, double p) {
  const int rows = lut_rows(d);
  if (rows <= 1) return 0.0;
  double v = 0.0;
  switch (d.layout) {
    case LutLayout::Distance:
      return 0.0;
    case LutLayout::DistanceTurbidity: {
      const double e = kLutTurbidityEpsilon;
      const double t = std::clamp(p, d.turbidity_min, d.turbidity_max);
      v = std::log1p((t - d.turbidity_min) / e) /
          std::log1p((d.turbidity_max - d.turbidity_min) / e);
      break;
    }
    case LutLayout::DistanceElevation: {
      const double w0 = elevation_warp(d.elevation_min_rad),
                   w1 = elevation_warp(d.elevation_max_rad);
      v = (elevation_warp(std::clamp(p, d.elevation_min_rad, d.elevation_max_rad)) - w0) /
          (w1 - w0);
      break;
    }
  }
  return std::clamp(v, 0.0, 1.0) * (rows - 1);
}

double lut_buffer_row(const LutDesc& d, double row) {
  return d.row_order == LutRowOrder::BottomUp ? (lut_rows(d) - 1) - row : row;
}

std::array<double, 2> lut_texel_params(const LutDesc& d, double x, double y) {
  require_range(x, 0.0, d.width - 1.0, "x");
  require_range(y, 0.0, lut_rows(d) - 1.0, "y");
  return {lut_column_distance_m(d, x), lut_row_parameter(d, lut_buffer_row(d, y))};
}

std::array<double, 2> lut_texture_coordinates(const LutDesc& d, double distance_m,
                                              double row_parameter) {
  require_finite(distance_m, "distance_m");
  require_finite(row_parameter, "row_parameter");
  // Texel centres: column i and buffer row r sit at (i + 1/2)/W and (r + 1/2)/H.
  return {(lut_distance_column(d, distance_m) + 0.5) / d.width,
          (lut_buffer_row(d, lut_parameter_row(d, row_parameter)) + 0.5) / lut_rows(d)};
}

namespace {

// One row of Γ: acc_c[i] = Σ_λ w_c,λ · exp(−(β_R,λ·sR_i + β_M,λ·sM_i)). λ outer, texels inner, so
// the inner loop has independent lanes and vectorises without reassociating sums. Cloned for
// AVX2 (8 lanes) with a baseline x86-64 fallback, chosen at load time (ifunc); feature-based, not
// "arch=": an arch= clone only matches CPUs that report that exact model.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
__attribute__((target_clones("avx2", "default")))
#endif
void fill_row(const CameraResponse& r, const std::vector<float>& beta_r, const std::vector<float>& beta_m,
              const std::vector<float>& s_r, const std::vector<float>& s_m, bool slanted,
              std::vector<float>& acc_r, std::vector<float>& acc_g, std::vector<float>& acc_b) {
  const std::size_t w = s_r.size();
  std::fill(acc_r.begin(), acc_r.end(), 0.0f);
  std::fill(acc_g.begin(), acc_g.end(), 0.0f);
  std::fill(acc_b.begin(), acc_b.end(), 0.0f);
  float* __restrict ar = acc_r.data();
  float* __restrict ag = acc_g.data();
  float* __restrict ab = acc_b.data();
  const float* __restrict sr = s_r.data();
  const float* __restrict sm = s_m.data();
  for (std::size_t l = 0; l < beta_r.size(); ++l) {
    auto weight = [&](int c) {
      const float v = static_cast<float>(r.weight[c][l]);
      return v < kMinWeight ? 0.0f : v;  // keeps w·exp normal (see fast_exp.hpp)
    };
    const float wr = weight(0), wg = weight(1), wb = weight(2);
    if (wr == 0.0f && wg == 0.0f && wb == 0.0f) continue;  // outside the camera's band
    const float br = beta_r[l], bm = beta_m[l];
    if (!slanted) {
      const float b = br + bm;
      for (std::size_t i = 0; i < w; ++i) {
        const float e = fast_exp_nonpositive(-b * sr[i]);
        ar[i] += wr * e;
        ag[i] += wg * e;
        ab[i] += wb * e;
      }
    } else {
      for (std::size_t i = 0; i < w; ++i) {
        const float e = fast_exp_nonpositive(-(br * sr[i] + bm * sm[i]));
        ar[i] += wr * e;
        ag[i] += wg * e;
        ab[i] += wb * e;
      }
    }
  }
}

template <typename Texel>
void store_row(Texel* out, const std::vector<float>& r, const std::vector<float>& g,
               const std::vector<float>& b) {
  for (std::size_t i = 0; i < r.size(); ++i) {
    out[4 * i + 0] = Texel(std::clamp(r[i], 0.0f, 1.0f));
    out[4 * i + 1] = Texel(std::clamp(g[i], 0.0f, 1.0f));
    out[4 * i + 2] = Texel(std::clamp(b[i], 0.0f, 1.0f));
    out[4 * i + 3] = Texel(1.0f);
  }
}

}  // namespace

void fill_lut(const CameraResponse& response, const Atmosphere& atmosphere, const LutDesc& d,
              void* texels) {
  check_lut_desc(d);
  Atmosphere row_atm = atmosphere;
  if (d.layout == LutLayout::DistanceTurbidity) row_atm.turbidity = d.turbidity_min;
  check_atmosphere(row_atm);

  const std::size_t n = response.wavelength_nm.size();
  const std::size_t w = static_cast<std::size_t>(d.width);
  const double h0 = atmosphere.observer_height_m;
  std::vector<float> beta_r(n), beta_m(n), s_r(w), s_m(w), acc_r(w), acc_g(w), acc_b(w);
  std::vector<double> mie_slope(n), mie_at_1(n);
  for (std::size_t l = 0; l < n; ++l) {
    const double wl = response.wavelength_nm[l];
    beta_r[l] = static_cast<float>(beta_rayleigh_per_m(wl, h0, atmosphere.model));
    mie_at_1[l] = beta_mie_per_m(wl, 1.0, h0, atmosphere.model);
    mie_slope[l] = beta_mie_per_m_per_turbidity(wl, h0, atmosphere.model);
  }
  std::vector<double> distance(w);
  for (std::size_t i = 0; i < w; ++i)
    distance[i] = lut_column_distance_m(d, static_cast<double>(i));

  const int rows = lut_rows(d);
  for (int j = 0; j < rows; ++j) {
    const double T =
        d.layout == LutLayout::DistanceTurbidity ? lut_row_parameter(d, j) : atmosphere.turbidity;
    for (std::size_t l = 0; l < n; ++l)
      beta_m[l] = static_cast<float>(mie_at_1[l] + mie_slope[l] * (T - 1.0));
    const bool slanted = d.layout == LutLayout::DistanceElevation;
    const double sin_a = slanted ? std::sin(lut_row_parameter(d, j)) : 0.0;
    for (std::size_t i = 0; i < w; ++i) {
      s_r[i] = static_cast<float>(effective_path_m(distance[i], sin_a, kRayleighScaleHeight_m));
      s_m[i] = static_cast<float>(effective_path_m(distance[i], sin_a, kMieScaleHeight_m));
    }
    fill_row(response, beta_r, beta_m, s_r, s_m, slanted, acc_r, acc_g, acc_b);
    acc_r[0] = acc_g[0] = acc_b[0] = 1.0f;  // s = 0: exactly 1 (Σw rounds to 1 − 6e-8 in float)
    const std::size_t r = static_cast<std::size_t>(lut_buffer_row(d, j));
    if (d.format == TexelFormat::Rgba32f)
      store_row(static_cast<float*>(texels) + 4 * w * r, acc_r, acc_g, acc_b);
    else
      store_row(static_cast<Imath::half*>(texels) + 4 * w * r, acc_r, acc_g, acc_b);
  }
}

std::array<double, 3> sample_lut(const LutDesc& d, const void* texels, double distance_m,
                                 double parameter) {
  const double x = lut_distance_column(d, distance_m);
  const double y = lut_parameter_row(d, parameter);
  const int rows = lut_rows(d);
  const int x0 = std::min(static_cast<int>(x), d.width - 2);
  const int y0 = rows > 1 ? std::min(static_cast<int>(y), rows - 2) : 0;
  const double fx = x - x0, fy = rows > 1 ? y - y0 : 0.0;
  auto texel = [&](int xi, int yi, int c) -> double {
    const auto r = static_cast<std::size_t>(lut_buffer_row(d, yi));
    const std::size_t k = 4 * (r * d.width + xi) + c;
    return d.format == TexelFormat::Rgba32f
               ? static_cast<const float*>(texels)[k]
               : static_cast<float>(static_cast<const Imath::half*>(texels)[k]);
  };
  std::array<double, 3> out{};
  for (int c = 0; c < 3; ++c) {
    const double top = texel(x0, y0, c) * (1 - fx) + texel(x0 + 1, y0, c) * fx;
    const double bottom =
        rows > 1 ? texel(x0, y0 + 1, c) * (1 - fx) + texel(x0 + 1, y0 + 1, c) * fx : top;
    out[c] = top * (1 - fy) + bottom * fy;
  }
  return out;
}

// kLutTurbidityEpsilon as the text of its one definition, AERIAL_LUT_TURBIDITY_EPSILON ("0.25")
#define AERIAL_LUT_EPS_TEXT_(x) #x
#define AERIAL_LUT_EPS_TEXT_OF(x) AERIAL_LUT_EPS_TEXT_(x)
#define AERIAL_LUT_EPS_TEXT AERIAL_LUT_EPS_TEXT_OF(AERIAL_LUT_TURBIDITY_EPSILON)

std::string lut_mapping_string(const LutDesc& d) {
  const std::string u = "u=cbrt(s/s_max) (column i: s=s_max*(i/(W-1))^3)";
  switch (d.layout) {
    case LutLayout::Distance:
      return "cbrt-distance: " + u;
    case LutLayout::DistanceTurbidity:
      return "cbrt-distance/log-turbidity: " + u +
             "; v=ln(1+(T-T_min)/eps)/ln(1+(T_max-T_min)/eps), eps=" AERIAL_LUT_EPS_TEXT
             " (row j: v=j/(H-1)); "
             "texture coords ((u*(W-1)+0.5)/W, (v*(H-1)+0.5)/H)";
    case LutLayout::DistanceElevation:
      return "cbrt-distance/sqrt-elevation: " + u +
             "; v=(w(a)-w(a_min))/(w(a_max)-w(a_min)), w(a)=sign(a)*sqrt(|a|/(pi/2)) (row j: "
             "v=j/(H-1)); texture coords ((u*(W-1)+0.5)/W, (v*(H-1)+0.5)/H)";
  }
  return "";
}

std::string lut_row_order_string(const LutDesc& d) {
  const char* lo = d.layout == LutLayout::DistanceElevation ? "elevation min" : "T_min";
  const char* hi = d.layout == LutLayout::DistanceElevation ? "elevation max" : "T_max";
  if (d.layout == LutLayout::Distance) return "top-down: one row (scanline 0)";
  if (d.row_order == LutRowOrder::BottomUp)
    return std::string("bottom-up: scanline 0 is row H-1 = ") + hi +
           ", scanline H-1 is row 0 = " + lo +
           " (for loaders that put scanline 0 at v=1, e.g. three.js EXRLoader)";
  return std::string("top-down: scanline 0 is row 0 = ") + lo + ", scanline H-1 is row H-1 = " + hi;
}

}  // namespace aerial
