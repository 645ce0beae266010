#include "core/camera/calibration.hpp"

#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>

#include "core/common/bounded_file.hpp"
#include "core/common/constants.h"
#include "core/common/error.hpp"

namespace aerial {
namespace {

// A calibration's matrices: K is 3×3, D has 4 values; a declared matrix or list larger than this
// is refused before OpenCV allocates it (a 1 KB file may declare rows: 100000, cols: 100000).
constexpr int kMaxCalibrationMatrixValues = 16;

[[noreturn]] void fail_file(const std::string& path, const std::string& why) {
  fail(ErrorKind::Parse, "calibration file '", path_excerpt(path), "': ", why);
}

// OpenCV's FileStorage parsers recurse once per nesting level (a YAML/JSON [ or {, an indented
// YAML block, an XML element) and overflow the stack on deep files: the nesting is measured here,
// in one pass, before any parser sees the text. Every opener counts, wherever it stands (in a
// quoted string or a comment too: a calibration needs few), and the depth never drops below 0, so
// closers placed ahead cannot hide the openers that follow them.
void check_calibration_nesting(const std::string& path, const std::string& text) {
  int depth = 0, line = 1;
  std::size_t indent = 0;
  bool at_line_start = true;
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  const bool xml = first != std::string::npos && text[first] == '<';
  auto deep = [&](const char* what) {
    fail_file(path, "line " + std::to_string(line) + ": " + what + " nested deeper than " +
                        std::to_string(kMaxCalibrationNesting) +
                        " levels (a calibration is a few matrices)");
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const char next = i + 1 < text.size() ? text[i + 1] : '\0';
    if (c == '\n') {
      ++line, indent = 0, at_line_start = true;
      continue;
    }
    if (at_line_start) {
      // YAML block nesting: the indentation, with the "- " of sequence entries.
      if (c == ' ' || c == '\t' || c == '-') {
        if (++indent > kMaxCalibrationIndent)
          fail_file(path, "line " + std::to_string(line) + ": indented more than " +
                              std::to_string(kMaxCalibrationIndent) + " columns");
        continue;
      }
      at_line_start = false;
    }
    bool open = false, close = false;
    if (xml) {
      open = c == '<' && next != '/' && next != '?' && next != '!';
      close = (c == '<' && next == '/') || (c == '/' && next == '>');
    } else {
      open = c == '[' || c == '{';
      close = c == ']' || c == '}';
    }
    if (open && ++depth > kMaxCalibrationNesting) deep(xml ? "elements" : "[ and {");
    if (close && depth > 0) --depth;
  }
}

// The number of values a node holds, checked against kMaxCalibrationMatrixValues before OpenCV
// reads (and allocates) them.
void check_matrix_size(const std::string& path, const char* key, const cv::FileNode& node) {
  std::int64_t values = 0;
  if (node.isMap()) {
    const cv::FileNode rows = node["rows"], cols = node["cols"], data = node["data"];
    if (!rows.isInt() || !cols.isInt())
      fail_file(path, std::string(key) + ": an opencv-matrix needs integer rows and cols");
    const std::int64_t r = static_cast<int>(rows), c = static_cast<int>(cols);
    if (r < 1 || c < 1 || r * c > kMaxCalibrationMatrixValues)
      fail_file(path, std::string(key) + ": rows = " + std::to_string(r) +
                          ", cols = " + std::to_string(c) + " (at most " +
                          std::to_string(kMaxCalibrationMatrixValues) + " values)");
    if (!data.isSeq() || static_cast<std::int64_t>(data.size()) != r * c)
      fail_file(path, std::string(key) + ": data holds " +
                          std::to_string(data.isSeq() ? data.size() : 0) +
                          " values, rows × cols = " + std::to_string(r * c));
    return;
  }
  if (!node.isSeq()) return;
  for (const auto& item : node) {
    values += item.isSeq() ? static_cast<std::int64_t>(item.size()) : 1;
    if (values > kMaxCalibrationMatrixValues)
      fail_file(path, std::string(key) + ": more than " +
                          std::to_string(kMaxCalibrationMatrixValues) + " values");
  }
}

cv::Mat read_matrix(const std::string& path, const cv::FileStorage& fs, const char* key1,
                    const char* key2) {
  for (const char* key : {key1, key2}) {
    cv::FileNode node = fs[key];
    if (node.empty() || node.isNone()) continue;
    check_matrix_size(path, key, node);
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
  // Read once, bounded (a regular file of at most kMaxCalibrationFileBytes, its nesting checked),
  // then parsed from memory: the parser never opens the path itself.
  const std::string text = read_input_file(path, "calibration file", kMaxCalibrationFileBytes);
  check_calibration_nesting(path, text);
  cv::FileStorage fs;
  try {
    if (text.find_first_not_of(" \t\r\n") == std::string::npos ||
        !fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY))
      fail_file(path, "not an OpenCV YAML/XML/JSON FileStorage document");
  } catch (const cv::Exception& e) {
    if (e.code == cv::Error::StsNoMem)
      fail(ErrorKind::OutOfMemory, "calibration file '", path_excerpt(path), "': ", e.what());
    fail_file(path, excerpt(e.what(), 256));
  }
  cv::Mat K, D;
  try {
    K = read_matrix(path, fs, "K", "camera_matrix");
    D = read_matrix(path, fs, "D", "distortion_coefficients");
  } catch (const cv::Exception& e) {
    if (e.code == cv::Error::StsNoMem)
      fail(ErrorKind::OutOfMemory, "calibration file '", path_excerpt(path), "': ", e.what());
    fail_file(path, excerpt(e.what(), 256));
  }
  if (K.empty())
    fail(ErrorKind::Parse, "calibration file '", path,
         "': no camera matrix (key K or camera_matrix)");
  if (D.empty())
    fail(ErrorKind::Parse, "calibration file '", path,
         "': no distortion coefficients (key D or distortion_coefficients)");
  if (K.total() != 9)
    fail(ErrorKind::Parse, "calibration file '", path_excerpt(path), "': K has ", K.total(),
         " values, expected 9 (3x3)");
  if (D.total() != 4)
    fail(ErrorKind::Parse, "calibration file '", path_excerpt(path), "': D has ", D.total(),
         " values, expected 4 (k1..k4 of the Kannala-Brandt model)");
  for (int i = 0; i < 9; ++i) {
    const double v = K.at<double>(0, i);
    if (!std::isfinite(v))
      fail(ErrorKind::Parse, "calibration file '", path_excerpt(path), "': K[", i, "] = ", v);
    p->camera_matrix[i] = v;
  }
  for (int i = 0; i < 4; ++i) {
    const double v = D.at<double>(0, i);
    if (!std::isfinite(v))
      fail(ErrorKind::Parse, "calibration file '", path_excerpt(path), "': D[", i, "] = ", v);
    p->distortion[i] = v;
  }
  if (!(p->camera_matrix[0] > 0 && p->camera_matrix[4] > 0))
    fail(ErrorKind::Parse, "calibration file '", path_excerpt(path),
         "': K has fx = ", p->camera_matrix[0], ", fy = ", p->camera_matrix[4], ", expected > 0");
  if (p->width <= 0 || p->height <= 0) {
    cv::FileNode w = fs["image_width"], h = fs["image_height"];
    if (w.isInt() && h.isInt()) {
      // The image size a calibration declares is held to the default pixel limit, as an image
      // file's is (core/io/image_limits.hpp), and to sides of at most 65536.
      const std::int64_t width = static_cast<int>(w), height = static_cast<int>(h);
      if (width < 1 || height < 1 || width > 65536 || height > 65536 ||
          width * height > AERIAL_DEFAULT_MAX_IMAGE_PIXELS)
        fail_file(path, "image_width × image_height = " + std::to_string(width) + " × " +
                            std::to_string(height) + ": sides must be in [1, 65536] and the " +
                            "pixels at most " + std::to_string(AERIAL_DEFAULT_MAX_IMAGE_PIXELS));
      p->width = static_cast<int>(width);
      p->height = static_cast<int>(height);
    }
  }
  p->kind = ProjectionKind::KannalaBrandt;
}

}  // namespace aerial
