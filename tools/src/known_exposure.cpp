#include "known_exposure.hpp"

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/photo.hpp>

#include "mitsunaga_nayar.hpp"

namespace aerial_tools {
namespace {
constexpr int kExtendFromCode = 235, kSlopeCodes = 20;
// Robertson's alternation until the response moves by less than 1e-4 (OpenCV's defaults, 30
// iterations and 0.01, stop before it settles on a bracket of five frames).
constexpr int kRobertsonIterations = 200;
constexpr float kRobertsonThreshold = 1e-4f;
}  // namespace

InverseTable calibrate_known_exposure(const std::vector<Frame>& frames,
                                      const std::vector<double>& times,
                                      KnownExposureMethod method) {
  check_bracket(frames, CodeRange{});
  if (times.size() != frames.size())
    fail<InvalidArgument>("exposure_times_s: ", times.size(), " times for ", frames.size(),
                          " frames");
  std::vector<cv::Mat> images;
  std::vector<float> t;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (!(times[i] > 0) || !std::isfinite(times[i]))
      fail<InvalidArgument>("exposure_times_s[", i, "] = ", times[i], ": must be positive");
    const Frame& f = frames[i];
    cv::Mat rgb(f.height, f.width, CV_8UC3);
    for (int y = 0; y < f.height; ++y)
      for (int x = 0; x < f.width; ++x)
        for (int c = 0; c < 3; ++c) rgb.at<cv::Vec3b>(y, x)[c] = f.code(x, y, c);
    images.push_back(rgb);
    t.push_back(static_cast<float>(times[i]));
  }
  cv::Mat response;  // 256 x 1, CV_32FC3: radiance per code for unit time, channels as given
  if (method == KnownExposureMethod::Debevec)
    cv::createCalibrateDebevec()->process(images, response, t);
  else
    cv::createCalibrateRobertson(kRobertsonIterations, kRobertsonThreshold)
        ->process(images, response, t);
  InverseTable table{};
  for (int k = 0; k < kCodes; ++k)
    for (int c = 0; c < 3; ++c) table[c][k] = response.at<cv::Vec3f>(k, 0)[c];
  // Both methods weigh the codes near 255 least (Debevec's hat, Robertson's Gaussian), so the
  // curve there is the least determined, yet the table is normalised at 255: above
  // kExtendFromCode the curve is continued with its log slope over the kSlopeCodes codes below.
  for (int c = 0; c < 3; ++c) {
    const double hi = table[c][kExtendFromCode], lo = table[c][kExtendFromCode - kSlopeCodes];
    if (!(hi > 0) || !(lo > 0)) continue;
    const double slope = std::log(hi / lo) / kSlopeCodes;
    for (int k = kExtendFromCode + 1; k < kCodes; ++k)
      table[c][k] = hi * std::exp(slope * (k - kExtendFromCode));
  }
  make_monotone(&table);
  return table;
}

}  // namespace aerial_tools
