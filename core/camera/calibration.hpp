// Kannala–Brandt (cv::fisheye) calibration files: OpenCV FileStorage YAML/XML/JSON holding the
// camera matrix K (3×3; key "K" or "camera_matrix") and the four distortion coefficients D (key "D"
// or "distortion_coefficients"). Optional "image_width"/"image_height" are read when present.
#pragma once

#include <cstddef>
#include <string>

#include "core/camera/projection.hpp"

namespace aerial {

// The file is read bounded before any parser sees it: a regular file of at most
// kMaxCalibrationFileBytes (core/common/bounded_file.hpp), nested at most kMaxCalibrationNesting
// levels of [ and { (or XML elements) and indented at most kMaxCalibrationIndent columns (YAML
// blocks), each matrix at most 16 values.
constexpr int kMaxCalibrationNesting = 16;
constexpr std::size_t kMaxCalibrationIndent = 256;

// Sets p->camera_matrix, p->distortion and p->kind = KannalaBrandt (and the size if the file has
// one and p's is unset). Throws Io (unreadable, not a regular file), InvalidArgument (larger than
// the cap), Parse (malformed, too deep, missing K or D, wrong sizes).
void load_kannala_brandt_calibration(const std::string& path, Projection* p);

}  // namespace aerial
