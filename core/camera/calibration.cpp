#include "core/camera/calibration.hpp"

#include <cmath>
#include <fstream>
#include <opencv2/core.hpp>

#include "core/common/error.hpp"

namespace aerial {
namespace {

cv::Mat read_matrix(const cv::FileStorage& fs, const char* key1, const char* key2) {
  for (const char* key : {key1, key2}) {
    cv::FileNode node = fs[key];
    if (node.empty() || node.isNone()) continue;
    cv::Mat m;
    if (node.isMap()) {
      node >> m;  // !!opencv-matrix with rows, cols, dt, data
    } else if (node.isSeq()) {
      std::vector<double> values;
      for (const auto& item : node) {
        if (item.isSeq()) {
          for (const auto& v : item) values.push_back(static_cast<double>(v));
        } else {
          values.push_back(static_cast<double>(item));
        }
      }
      m = cv::Mat(values, true).reshape(1, 1);
    }
    if (!m.empty()) {
      cv::Mat d;
      m.convertTo(d, CV_64F);
      return d.reshape(1, 1);
    }
  }
  return cv::Mat();
}

}  // namespace

void load_kannala_brandt_calibration(const std::string& path, Projection* p) {
  {
    std::ifstream probe(path);
    if (!probe) fail(ErrorKind::Io, "calibration file '", path, "': cannot be opened");
  }
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ))
      fail(ErrorKind::Parse, "calibration file '", path,
           "': not an OpenCV YAML/XML/JSON FileStorage document");
  } catch (const cv::Exception& e) {
    if (e.code == cv::Error::StsNoMem)
      fail(ErrorKind::OutOfMemory, "calibration file '", path, "': ", e.what());
    fail(ErrorKind::Parse, "calibration file '", path, "': ", e.what());
  }
  cv::Mat K, D;
  try {
    K = read_matrix(fs, "K", "camera_matrix");
    D = read_matrix(fs, "D", "distortion_coefficients");
  } catch (const cv::Exception& e) {
    if (e.code == cv::Error::StsNoMem)
      fail(ErrorKind::OutOfMemory, "calibration file '", path, "': ", e.what());
    fail(ErrorKind::Parse, "calibration file '", path, "': ", e.what());
  }
  if (K.empty())
    fail(ErrorKind::Parse, "calibration file '", path,
         "': no camera matrix (key K or camera_matrix)");
  if (D.empty())
    fail(ErrorKind::Parse, "calibration file '", path,
         "': no distortion coefficients (key D or distortion_coefficients)");
  if (K.total() != 9)
    fail(ErrorKind::Parse, "calibration file '", path, "': K has ", K.total(),
         " values, expected 9 (3x3)");
  if (D.total() != 4)
    fail(ErrorKind::Parse, "calibration file '", path, "': D has ", D.total(),
         " values, expected 4 (k1..k4 of the Kannala-Brandt model)");
  for (int i = 0; i < 9; ++i) {
    const double v = K.at<double>(0, i);
    if (!std::isfinite(v))
      fail(ErrorKind::Parse, "calibration file '", path, "': K[", i, "] = ", v);
    p->camera_matrix[i] = v;
  }
  for (int i = 0; i < 4; ++i) {
    const double v = D.at<double>(0, i);
    if (!std::isfinite(v))
      fail(ErrorKind::Parse, "calibration file '", path, "': D[", i, "] = ", v);
    p->distortion[i] = v;
  }
  if (!(p->camera_matrix[0] > 0 && p->camera_matrix[4] > 0))
    fail(ErrorKind::Parse, "calibration file '", path, "': K has fx = ", p->camera_matrix[0],
         ", fy = ", p->camera_matrix[4], ", expected > 0");
  if (p->width <= 0 || p->height <= 0) {
    cv::FileNode w = fs["image_width"], h = fs["image_height"];
    if (w.isInt() && h.isInt()) {
      p->width = static_cast<int>(w);
      p->height = static_cast<int>(h);
    }
  }
  p->kind = ProjectionKind::KannalaBrandt;
}

}  // namespace aerial
