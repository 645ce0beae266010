// Kannala–Brandt (cv::fisheye) calibration files: OpenCV FileStorage YAML/XML/JSON holding the
// camera matrix K (3×3; key "K" or "camera_matrix") and the four distortion coefficients D (key "D"
// or "distortion_coefficients"). Optional "image_width"/"image_height" are read when present.
#pragma once

#include <string>

#include "core/camera/projection.hpp"

namespace aerial {

// Sets p->camera_matrix, p->distortion and p->kind = KannalaBrandt (and the size if the file has
// one and p's is unset). Throws Io (unreadable), Parse (malformed, missing K or D, wrong sizes).
void load_kannala_brandt_calibration(const std::string& path, Projection* p);

}  // namespace aerial
