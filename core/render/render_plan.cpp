// Validation and planning of a render call (render_plan.hpp): every argument is checked here,
// once, before a pixel is touched (the views by check_image_view, the one validation of a view's
// fields; the C ABI's render entry points only map their enums); the kernels trust the plan.
#include "core/render/render_plan.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "core/common/error.hpp"
#include "core/common/image_view_check.hpp"
#include "core/render/srgb_codec.hpp"

namespace aerial::render {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

const char* format_name(PixelFormat f) {
  switch (f) {
    case PixelFormat::RGB8:
      return "RGB8";
    case PixelFormat::RGBA8:
      return "RGBA8";
    case PixelFormat::BGR8:
      return "BGR8";
    case PixelFormat::RGB32F:
      return "RGB32F";
    case PixelFormat::RGBA32F:
      return "RGBA32F";
    case PixelFormat::R32F:
      return "R32F";
    case PixelFormat::R8:
      return "R8";
  }
  return "unknown";
}

void check_same_size(const ImageView& v, const ImageView& src, const char* name) {
  if (v.width != src.width || v.height != src.height)
    fail(ErrorKind::InvalidArgument, name, " size ", v.width, "x", v.height,
         ": must match src size ", src.width, "x", src.height);
}

// Byte range [first, last) a view touches.
void view_range(const ImageView& v, const unsigned char** first, const unsigned char** last) {
  *first = static_cast<const unsigned char*>(v.data);
  *last = *first + v.stride_bytes * (v.height - 1) +
          static_cast<std::int64_t>(v.width) * bytes_per_pixel(v.format);
}

bool overlaps(const ImageView& a, const ImageView& b) {
  const unsigned char *a0, *a1, *b0, *b1;
  view_range(a, &a0, &a1);
  view_range(b, &b0, &b1);
  return a0 < b1 && b0 < a1;
}

// The kernels compute in float: an airlight beyond FLT_MAX becomes inf and the output NaN.
void check_airlight(const std::array<double, 3>& a, const char* name, bool positive) {
  for (int c = 0; c < 3; ++c) {
    if (!std::isfinite(a[c]) || a[c] < 0 || (positive && a[c] == 0))
      fail(ErrorKind::InvalidArgument, name, "[", c, "] = ", a[c],
           positive ? ": must be finite and > 0 (Eq. 18 divides by it)"
                    : ": must be finite and ≥ 0");
    if (a[c] > FLT_MAX)
      fail(ErrorKind::InvalidArgument, name, "[", c, "] = ", a[c],
           ": must be ≤ FLT_MAX (3.4e38; the kernels compute in float)");
  }
}

}  // namespace

void check_render_options(RenderOp op, const RenderOptions& o) {
  const bool transfer = op == RenderOp::Transfer;
  check_airlight(o.airlight_rgb, "airlight_rgb", transfer);
  if (!transfer) {  // unused by apply and remove, but never beyond float range
    for (int c = 0; c < 3; ++c)
      if (std::isfinite(o.target_airlight_rgb[c]) && o.target_airlight_rgb[c] > FLT_MAX)
        fail(ErrorKind::InvalidArgument, "target_airlight_rgb[", c,
             "] = ", o.target_airlight_rgb[c],
             ": must be ≤ FLT_MAX (3.4e38; the kernels compute in float)");
  } else {
    check_airlight(o.target_airlight_rgb, "target_airlight_rgb", false);
    // Eq. 18 divides by the source airlight: a normal float, and the gain I∞²/I∞¹ bounded.
    for (int c = 0; c < 3; ++c) {
      const double a = o.airlight_rgb[c], b = o.target_airlight_rgb[c];
      if (a < FLT_MIN)
        fail(ErrorKind::InvalidArgument, "airlight_rgb[", c, "] = ", a,
             ": the source airlight of transfer must be ≥ 1.2e-38 (FLT_MIN; Eq. 18 divides by "
             "it)");
      if (b / a > kMaxTransferGain)
        fail(ErrorKind::InvalidArgument, "target_airlight_rgb[", c, "] = ", b, " / airlight_rgb[",
             c, "] = ", a, ": the transfer gain must be ≤ 1e30");
    }
  }
  // A floor below kMinGammaFloor is refused for every operation (apply ignores the floor).
  if (std::isfinite(o.remove_gamma_floor) && o.remove_gamma_floor > 0 &&
      o.remove_gamma_floor < kMinGammaFloor)
    fail(ErrorKind::InvalidArgument, "remove_gamma_floor = ", o.remove_gamma_floor,
         ": must be in [1e-6, 1] (smaller floors amplify haze removal beyond float range)");
  if (op != RenderOp::Apply && !(o.remove_gamma_floor > 0.0 && o.remove_gamma_floor <= 1.0))
    fail(ErrorKind::InvalidArgument, "remove_gamma_floor = ", o.remove_gamma_floor,
         ": must be in (0, 1]");
  const bool ring = o.airlight_ring_rgb != nullptr || o.airlight_ring_count != 0;
  if (ring) {
    if (transfer)
      fail(ErrorKind::Unsupported,
           "airlight_ring_rgb: transfer takes one airlight per atmosphere "
           "(airlight_rgb, target_airlight_rgb); pass airlight_ring_rgb = NULL");
    if (o.airlight_ring_rgb == nullptr)
      fail(ErrorKind::InvalidArgument,
           "airlight_ring_rgb is NULL with airlight_ring_count = ", o.airlight_ring_count);
    if (o.airlight_ring_count < 1 || o.airlight_ring_count > 65536)
      fail(ErrorKind::InvalidArgument, "airlight_ring_count = ", o.airlight_ring_count,
           ": must be in [1, 65536]");
    for (int i = 0; i < 3 * o.airlight_ring_count; ++i)
      if (!(o.airlight_ring_rgb[i] >= 0.0f && o.airlight_ring_rgb[i] <= FLT_MAX))
        fail(ErrorKind::InvalidArgument, "airlight_ring_rgb[", i, "] = ", o.airlight_ring_rgb[i],
             ": must be finite and ≥ 0");
    if (o.view_azimuth == nullptr)
      fail(ErrorKind::InvalidArgument,
           "view_azimuth is NULL: the airlight ring needs each "
           "pixel's view azimuth (R32F, rad)");
  }
  render_thread_count(o, 1);
}

int render_thread_count(const RenderOptions& o, int default_thread_count) {
  if (o.thread_count < 0 || o.thread_count > 1024)
    fail(ErrorKind::InvalidArgument, "thread_count = ", o.thread_count, ": must be in [0, 1024]");
  return o.thread_count > 0 ? o.thread_count : default_thread_count;
}

std::uint32_t apply_above_linear_bits(const GammaTable& table, const float airlight[3]) {
  if (!table.non_increasing()) return ~0u;
  for (int c = 0; c < 3; ++c)
    if (!(airlight[c] >= 0.0f)) return ~0u;
  const float* knots = table.knots();
  auto above = [&](int j) {  // the kernels' c0 = B − A·K (B = A), in float
    for (int c = 0; c < 3; ++c)
      if (!(airlight[c] - airlight[c] * knots[4 * j + c] >= kSrgbPolyLinearBelow)) return false;
    return true;
  };
  const int knot_count = table.knot_count();
  if (knot_count < 1 || !above(knot_count - 1)) return ~0u;
  int lo = -1, hi = knot_count - 1;  // above(hi); lo = −1 or !above(lo); above only grows with j
  while (hi - lo > 1) {
    const int mid = lo + (hi - lo) / 2;
    (above(mid) ? hi : lo) = mid;
  }
  return table.lo_bits() + (static_cast<std::uint32_t>(hi) << GammaTable::kShift);
}

Plan make_plan(RenderOp op, const RenderAtmosphere& from, const RenderAtmosphere* to,
               const ImageView& src, const ImageView& depth, const ImageView& dst,
               const RenderOptions& o, int thread_count) {
  // ---- validate everything before touching a pixel ----
  check_image_view(src, "src");
  check_image_view(dst, "dst");
  check_image_view(depth, "depth");
  switch (src.format) {
    case PixelFormat::RGB8:
    case PixelFormat::RGBA8:
    case PixelFormat::BGR8:
    case PixelFormat::RGB32F:
    case PixelFormat::RGBA32F:
      break;
    default:
      fail(ErrorKind::Unsupported, "src.format = ", format_name(src.format),
           ": expected RGB8, RGBA8, BGR8, RGB32F or RGBA32F");
  }
  if (is_float(src.format) && src.transfer != Transfer::Linear)
    fail(ErrorKind::Unsupported, "src.transfer = sRGB for ", format_name(src.format),
         ": float images must be linear");
  if (dst.format != src.format)
    fail(ErrorKind::InvalidArgument, "dst.format = ", format_name(dst.format),
         ": must match src.format = ", format_name(src.format));
  if (!is_float(src.format) && dst.transfer != src.transfer)
    fail(ErrorKind::InvalidArgument, "dst.transfer = ", static_cast<int>(dst.transfer),
         ": must match src.transfer = ", static_cast<int>(src.transfer));
  check_same_size(dst, src, "dst");
  if (depth.format != PixelFormat::R32F)
    fail(ErrorKind::InvalidArgument, "depth.format = ", format_name(depth.format),
         ": expected R32F (metres)");
  check_same_size(depth, src, "depth");
  const bool in_place = dst.data == src.data && dst.stride_bytes == src.stride_bytes;
  if (!in_place && overlaps(src, dst))
    fail(ErrorKind::InvalidArgument,
         "dst overlaps src without being the same view: "
         "pass dst = src for in-place rendering or separate memory");
  if (overlaps(depth, dst)) fail(ErrorKind::InvalidArgument, "dst overlaps depth");
  if (o.mask) {
    check_image_view(*o.mask, "options->mask");
    if (o.mask->format != PixelFormat::R8)
      fail(ErrorKind::InvalidArgument, "mask.format = ", format_name(o.mask->format),
           ": expected R8");
    check_same_size(*o.mask, src, "mask");
    if (overlaps(*o.mask, dst)) fail(ErrorKind::InvalidArgument, "dst overlaps mask");
  }
  if (op == RenderOp::Transfer && to == nullptr)
    fail(ErrorKind::InvalidArgument, "to is NULL: transfer needs a destination atmosphere");
  check_render_options(op, o);
  const bool ring = o.airlight_ring_rgb != nullptr || o.airlight_ring_count != 0;
  if (ring) {
    check_image_view(*o.view_azimuth, "options->view_azimuth");
    if (o.view_azimuth->format != PixelFormat::R32F)
      fail(ErrorKind::InvalidArgument,
           "view_azimuth.format = ", format_name(o.view_azimuth->format), ": expected R32F (rad)");
    check_same_size(*o.view_azimuth, src, "view_azimuth");
    if (overlaps(*o.view_azimuth, dst))
      fail(ErrorKind::InvalidArgument, "dst overlaps view_azimuth");
  }
  if (thread_count < 1 || thread_count > 1024)
    fail(ErrorKind::InvalidArgument, "thread_count = ", thread_count, ": must be in [1, 1024]");

  // ---- plan ----
  Plan p{};
  p.op = op;
  p.from = &from;
  p.to = to;
  p.src = &src;
  p.depth = &depth;
  p.dst = &dst;
  p.mask = o.mask;
  p.azimuth = ring ? o.view_azimuth : nullptr;
  p.ring = ring ? o.airlight_ring_rgb : nullptr;
  p.ring_count = ring ? o.airlight_ring_count : 0;
  p.exact = o.exact;
  p.in_place = in_place;
  p.gamma_floor = static_cast<float>(o.remove_gamma_floor);
  p.inverse_floor = static_cast<float>(1.0 / o.remove_gamma_floor);
  for (int c = 0; c < 3; ++c) {
    p.airlight[c] = static_cast<float>(o.airlight_rgb[c]);
    p.target[c] = static_cast<float>(o.target_airlight_rgb[c]);
    p.ratio[c] = op == RenderOp::Transfer
                     ? static_cast<float>(o.target_airlight_rgb[c] / o.airlight_rgb[c])
                     : 1.0f;
  }
  const bool bgr = src.format == PixelFormat::BGR8;
  p.lane[0] = bgr ? 2 : 0;
  p.lane[1] = 1;
  p.lane[2] = bgr ? 0 : 2;
  p.channels = channel_count(src.format);

  double skip = from.skip_distance_m;
  if (op == RenderOp::Transfer) {
    const bool same_airlight = o.airlight_rgb == o.target_airlight_rgb;
    skip = same_airlight ? std::min(skip, to->skip_distance_m) : 0.0;
  }
  float skip_f = static_cast<float>(skip);
  if (skip_f > skip) skip_f = std::nextafter(skip_f, 0.0f);  // never skip past the exact bound
  p.skip_m = std::isfinite(skip_f) ? skip_f : FLT_MAX;
  p.floor_m = kInf;
  if (op != RenderOp::Apply) {
    // Beyond floor_m the clamp acts: remove: min_c Γ_c < floor; transfer: max_c Γ²_c/Γ¹_c >
    // 1/floor. Found from the Γ the kernel uses (table or exact) by bisection (Γ and Γ¹/Γ²
    // non-increasing).
    const GammaTable& t1 = from.table;
    const GammaTable* t2 = op == RenderOp::Transfer ? &to->table : nullptr;
    const bool exact = o.exact;
    auto gamma_of = [&](const RenderAtmosphere& a, const GammaTable& t, double s) {
      if (exact) return a.gamma_exact(s);
      float g[3];
      t.lookup(static_cast<float>(s), g);
      return std::array<double, 3>{g[0], g[1], g[2]};
    };
    auto clamped_quantity = [&](double s) {
      std::array<double, 3> g = gamma_of(from, t1, s);
      if (t2 != nullptr) {
        const std::array<double, 3> g2 = gamma_of(*to, *t2, s);
        for (int c = 0; c < 3; ++c) g[c] = g[c] / std::max(g2[c], 1e-300);
      }
      return g;
    };
    const double fd = distance_where_gamma_falls_below(clamped_quantity, o.remove_gamma_floor);
    p.floor_m = std::isfinite(fd) ? static_cast<float>(fd) : kInf;
  }

  p.skip_distance_m = skip;
  p.apply_above_linear_bits =
      op == RenderOp::Apply ? apply_above_linear_bits(from.table, p.airlight) : ~0u;
  return p;
}

}  // namespace aerial::render
