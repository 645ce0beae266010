// Projections: the docs/cli.md conventions, round trips, and Kannala–Brandt against OpenCV's
// cv::fisheye.
#include "core/camera/projection.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/calib3d.hpp>

#include "core/camera/calibration.hpp"
#include "core/common/error.hpp"

namespace aerial {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kRoundTripTol = 1e-9;  // pixels; double arithmetic through trig and Newton

Projection fisheye(ProjectionKind k, int w, int h) {
  Projection p;
  p.kind = k;
  p.width = w;
  p.height = h;
  return p;
}

TEST(Projection, UpwardFisheyeNorthTopEastLeft) {
  for (auto kind : {ProjectionKind::FisheyeEquidistant, ProjectionKind::FisheyeEquisolid}) {
    Projector pr(fisheye(kind, 200, 100));
    Direction d;
    ASSERT_TRUE(pr.pixel_to_direction(100, 50, &d));
    EXPECT_NEAR(d.zenith_rad, 0, 1e-12);
    ASSERT_TRUE(pr.pixel_to_direction(100, 1, &d));  // near the top edge of the circle
    EXPECT_NEAR(d.azimuth_rad, 0, 1e-9);             // north
    ASSERT_TRUE(pr.pixel_to_direction(51, 50, &d));  // left
    EXPECT_NEAR(d.azimuth_rad, M_PI / 2, 1e-9);      // east
    ASSERT_TRUE(pr.pixel_to_direction(149, 50, &d));
    EXPECT_NEAR(d.azimuth_rad, 3 * M_PI / 2, 1e-9);   // west at the right
    EXPECT_FALSE(pr.pixel_to_direction(10, 50, &d));  // outside the circle of radius 50
    // The circle's rim is the horizon for fov = 180°.
    ASSERT_TRUE(pr.pixel_to_direction(100, 0.0, &d));
    EXPECT_NEAR(d.zenith_rad, M_PI / 2, 1e-12);
  }
  Projector eq(fisheye(ProjectionKind::FisheyeEquidistant, 200, 200));
  Direction d;
  ASSERT_TRUE(eq.pixel_to_direction(100, 50, &d));  // r = R/2 → θ = 45° (equidistant)
  EXPECT_NEAR(d.zenith_rad, 45 * kDeg, 1e-12);
  Projector es(fisheye(ProjectionKind::FisheyeEquisolid, 200, 200));
  ASSERT_TRUE(es.pixel_to_direction(100, 50, &d));  // r/R = sin(θ/2)/sin(45°)
  EXPECT_NEAR(d.zenith_rad, 2 * std::asin(0.5 * std::sin(M_PI / 4)), 1e-12);
}

TEST(Projection, NorthOffsetRotatesTheTop) {
  Projection p = fisheye(ProjectionKind::FisheyeEquidistant, 100, 100);
  p.north_rad = 30 * kDeg;
  Projector pr(p);
  Direction d;
  ASSERT_TRUE(pr.pixel_to_direction(50, 10, &d));
  EXPECT_NEAR(d.azimuth_rad, 30 * kDeg, 1e-9);
  ASSERT_TRUE(pr.pixel_to_direction(10, 50, &d));
  EXPECT_NEAR(d.azimuth_rad, 120 * kDeg, 1e-9);
}

TEST(Projection, EquirectangularConvention) {
  Projection p;
  p.kind = ProjectionKind::Equirectangular;
  p.width = 360;
  p.height = 180;
  p.north_rad = 10 * kDeg;
  Projector pr(p);
  Direction d;
  ASSERT_TRUE(pr.pixel_to_direction(0.0, 0.5, &d));
  EXPECT_NEAR(d.zenith_rad, 0.5 * kDeg, 1e-12);
  EXPECT_NEAR(d.azimuth_rad, 10 * kDeg, 1e-9);
  ASSERT_TRUE(pr.pixel_to_direction(90.0, 90.0, &d));
  EXPECT_NEAR(d.zenith_rad, 90 * kDeg, 1e-12);
  EXPECT_NEAR(d.azimuth_rad, 100 * kDeg, 1e-9);
}

TEST(Projection, RoundTripsAllKindsWithTilt) {
  const double c = std::cos(0.2), s = std::sin(0.2);
  for (int k = 0; k < 4; ++k) {
    Projection p;
    p.kind = static_cast<ProjectionKind>(k);
    p.width = 640;
    p.height = 480;
    p.north_rad = 0.7;
    p.camera_matrix = {200, 0.5, 320, 0, 201, 240, 0, 0, 1};
    p.distortion = {0.02, -0.01, 0.003, -0.0005};
    p.rotation = {1, 0, 0, 0, c, -s, 0, s, c};  // tilted 0.2 rad about east
    Projector pr(p);
    int checked = 0;
    for (double y = 3.5; y < 480; y += 37)
      for (double x = 2.5; x < 640; x += 41) {
        Direction d;
        if (!pr.pixel_to_direction(x, y, &d)) continue;
        double px, py;
        ASSERT_TRUE(pr.direction_to_pixel(d, &px, &py)) << "kind " << k << " at " << x << "," << y;
        EXPECT_NEAR(px, x, kRoundTripTol) << "kind " << k;
        EXPECT_NEAR(py, y, kRoundTripTol) << "kind " << k;
        ++checked;
      }
    EXPECT_GT(checked, 50) << "kind " << k;
  }
}

TEST(Projection, KannalaBrandtMatchesOpenCv) {
  Projection p;
  p.kind = ProjectionKind::KannalaBrandt;
  p.width = 1280;
  p.height = 960;
  p.camera_matrix = {330, 0, 641.3, 0, 329, 478.9, 0, 0, 1};
  p.distortion = {0.05, -0.02, 0.004, -0.0007};
  Projector pr(p);
  const cv::Matx33d K(330, 0, 641.3, 0, 329, 478.9, 0, 0, 1);
  const cv::Vec4d D(0.05, -0.02, 0.004, -0.0007);
  for (double theta_deg = 5; theta_deg < 72; theta_deg += 13)
    for (double az_deg = 0; az_deg < 360; az_deg += 47) {
      const Direction d{theta_deg * kDeg, az_deg * kDeg};
      // Our world → OpenCV camera for the upward camera: X = west, Y = south, Z = up.
      const glm::dvec3 w = to_vector(d);
      std::vector<cv::Point3d> obj{{-w.x, -w.y, w.z}};
      std::vector<cv::Point2d> img;
      cv::fisheye::projectPoints(obj, img, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D);
      double x, y;
      ASSERT_TRUE(pr.direction_to_pixel(d, &x, &y));
      EXPECT_NEAR(x - 0.5, img[0].x, 1e-6);  // OpenCV puts pixel centres at integers
      EXPECT_NEAR(y - 0.5, img[0].y, 1e-6);
    }
}

TEST(Calibration, LoadsYamlAndJsonAndRejectsMissingKeys) {
  const std::string dir = ::testing::TempDir();
  const std::string yaml = dir + "/kb.yaml", json = dir + "/kb.json", bad = dir + "/noD.yaml";
  {
    cv::FileStorage fs(yaml, cv::FileStorage::WRITE);
    fs << "K" << cv::Mat(cv::Matx33d(300, 0, 320, 0, 301, 240, 0, 0, 1));
    fs << "D" << cv::Mat(cv::Vec4d(0.1, 0.01, 0.001, 0.0001));
    fs << "image_width" << 640 << "image_height" << 480;
  }
  {
    std::ofstream f(json);
    f << R"({"camera_matrix": [[310, 0, 320], [0, 311, 240], [0, 0, 1]],
             "distortion_coefficients": [0.1, 0.0, 0.0, 0.0]})";
  }
  {
    cv::FileStorage fs(bad, cv::FileStorage::WRITE);
    fs << "K" << cv::Mat(cv::Matx33d(300, 0, 320, 0, 301, 240, 0, 0, 1));
  }
  Projection p;
  load_kannala_brandt_calibration(yaml, &p);
  EXPECT_EQ(p.kind, ProjectionKind::KannalaBrandt);
  EXPECT_DOUBLE_EQ(p.camera_matrix[4], 301);
  EXPECT_DOUBLE_EQ(p.distortion[3], 0.0001);
  EXPECT_EQ(p.width, 640);
  Projection q;
  load_kannala_brandt_calibration(json, &q);
  EXPECT_DOUBLE_EQ(q.camera_matrix[0], 310);
  EXPECT_DOUBLE_EQ(q.distortion[0], 0.1);
  Projection r;
  try {
    load_kannala_brandt_calibration(bad, &r);
    FAIL() << "no D accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Parse);
    EXPECT_NE(std::string(e.what()).find("distortion"), std::string::npos);
  }
  try {
    load_kannala_brandt_calibration(dir + "/does-not-exist.yaml", &r);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Io);
  }
}

TEST(Projection, RejectsBadFields) {
  Projection p = fisheye(ProjectionKind::FisheyeEquidistant, 0, 10);
  EXPECT_THROW(validate_projection(p), Error);
  p.width = 10;
  p.fov_rad = NAN;
  EXPECT_THROW(validate_projection(p), Error);
  p.fov_rad = M_PI;
  p.rotation = {1, 0, 0, 0, 1, 0, 0, 0, -1};  // a reflection
  EXPECT_THROW(validate_projection(p), Error);
}

}  // namespace
}  // namespace aerial
