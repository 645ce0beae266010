// The depth scan (render_plan.hpp), included into each kernel translation unit inside its own
// namespace (fast_kernels_*.cpp: compiled for that instruction set; reference_kernel.cpp): per row,
// validate depth (NaN or negative is an error; −0, 0 and +inf are "no geometry") and the view
// azimuth where a pixel is processed, count the processed pixels and those beyond the clamp's
// distance, mark rows where every pixel is processed and none is near (Plan::row_fast), and grow
// the bounding box. Integer tests on the float bits keep the loop
// vectorisable. Needs <algorithm>, <cfloat>, <cmath> and render_plan.hpp before it.

template <bool kMask, bool kAzimuth>
void scan_row(const Plan& p, int y, StripeScan& out) {
  const int w = p.src->width;
  const float* d = p.depth->row<const float>(y);
  const std::uint8_t* m = kMask ? p.mask->row<const std::uint8_t>(y) : nullptr;
  const float* az = kAzimuth ? p.azimuth->row<const float>(y) : nullptr;
  // On the bits of non-negative floats the order is the integer order, so the tests are integer
  // compares (no float compares: they keep GCC from vectorising under -ftrapping-math).
  // Bad: NaN (> +inf bits) or sign bit set, except −0 (no geometry, like +0).
  const std::uint32_t* db = reinterpret_cast<const std::uint32_t*>(d);
  const std::uint32_t skip = float_bits(p.skip_m), floor_b = float_bits(p.floor_m);
  std::uint32_t bad = 0, bad_az = 0, need_count = 0, below = 0;  // w ≤ 65536: no overflow
  std::uint32_t nearest = ~0u;  // the smallest depth bits of a processed pixel
  for (int x = 0; x < w; ++x) {
    const std::uint32_t v = db[x];
    bad |= (v > kInfBits) & (v != kNegZeroBits);
    std::uint32_t need = (v > skip) & (v < kInfBits);
    if (kMask) need &= (m[x] != 0);
    if (kAzimuth)
      bad_az |= need & ((reinterpret_cast<const std::uint32_t*>(az)[x] & 0x7fffffffu) >= kInfBits);
    need_count += need;
    below += need & (v > floor_b);
    const std::uint32_t v_need = v | (need - 1u);  // ~0 where not processed
    nearest = v_need < nearest ? v_need : nearest;
  }
  if (y < p.row_fast_count)
    p.row_fast[y] = need_count == static_cast<std::uint32_t>(w) &&
                    nearest >= p.apply_above_linear_bits && !(bad | bad_az);
  auto needed = [&](int x) {
    const std::uint32_t v = db[x];
    return v > skip && v < kInfBits && (!kMask || m[x] != 0);
  };
  int lo = 0, hi = w - 1;
  if (need_count > 0 && !(bad | bad_az)) {
    while (!needed(lo)) ++lo;
    while (!needed(hi)) --hi;
  }
  if (bad | bad_az) {
    for (int x = 0; x < w; ++x) {
      const float v = d[x];
      if (!(v >= 0.0f)) {
        out.bad_kind = 1, out.bad_x = x, out.bad_y = y, out.bad_value = v;
        return;
      }
      int need = (v > p.skip_m) & (v < std::numeric_limits<float>::infinity());
      if (kMask) need &= (m[x] != 0);
      if (kAzimuth && need && !(std::fabs(az[x]) <= FLT_MAX)) {
        out.bad_kind = 2, out.bad_x = x, out.bad_y = y, out.bad_value = az[x];
        return;
      }
    }
  }
  out.need += need_count;
  out.below += below;
  if (need_count > 0) {
    out.x0 = std::min(out.x0, lo);
    out.x1 = std::max(out.x1, hi + 1);
    out.y0 = std::min(out.y0, y);
    out.y1 = std::max(out.y1, y + 1);
  }
}

void scan_rows(const Plan& p, int y_begin, int y_end, StripeScan& out) {
  auto fn = p.mask ? (p.azimuth ? scan_row<true, true> : scan_row<true, false>)
                   : (p.azimuth ? scan_row<false, true> : scan_row<false, false>);
  for (int y = y_begin; y < y_end && out.bad_kind == 0; ++y) fn(p, y, out);
}
