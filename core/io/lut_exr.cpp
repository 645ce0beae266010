#include "core/io/lut_exr.hpp"

#include "core/io/exr.hpp"

namespace aerial {

void write_lut_exr(const LutDesc& d, const void* texels, const std::string& path,
                   const std::string& version) {
  check_lut_desc(d);
  ExrAttributes a;
  static const char* layouts[3] = {"distance", "distance-turbidity", "distance-elevation"};
  a.strings.emplace_back("aerial.layout", layouts[static_cast<int>(d.layout)]);
  a.ints.emplace_back("aerial.width", d.width);
  a.ints.emplace_back("aerial.height", lut_rows(d));
  a.floats.emplace_back("aerial.maxDistanceM", static_cast<float>(d.max_distance_m));
  if (d.layout == LutLayout::DistanceTurbidity) {
    a.floats.emplace_back("aerial.turbidityMin", static_cast<float>(d.turbidity_min));
    a.floats.emplace_back("aerial.turbidityMax", static_cast<float>(d.turbidity_max));
  }
  if (d.layout == LutLayout::DistanceElevation) {
    a.floats.emplace_back("aerial.elevationMinRad", static_cast<float>(d.elevation_min_rad));
    a.floats.emplace_back("aerial.elevationMaxRad", static_cast<float>(d.elevation_max_rad));
  }
  a.strings.emplace_back("aerial.mapping", lut_mapping_string(d));
  a.strings.emplace_back("aerial.rowOrder", lut_row_order_string(d));
  a.strings.emplace_back("aerial.textureFormat",
                         d.format == TexelFormat::Rgba16f ? "rgba16f" : "rgba32f");
  if (!version.empty()) a.strings.emplace_back("aerial.version", version);
  write_exr_rgba(path, d.width, lut_rows(d), texels, d.format == TexelFormat::Rgba16f, &a);
}

}  // namespace aerial
