#include "camruler/stereo/board_calibration.h"
#include "camruler/stereo/rectifier.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>

namespace camruler::stereo {
namespace {

constexpr double kPxPerMm = 4.0;

// A chessboard with inner_corners corners and a white margin of one square, kPxPerMm px per mm;
// board point (0, 0) (the first inner corner) lies at pixel (2 * square, 2 * square) * kPxPerMm.
cv::Mat board_texture(const BoardSpec& board) {
  const int squares_x = board.inner_corners.width + 1, squares_y = board.inner_corners.height + 1;
  const double s = board.square_mm * kPxPerMm;
  cv::Mat img(int((squares_y + 2) * s), int((squares_x + 2) * s), CV_8U, cv::Scalar(230));
  for (int r = 0; r < squares_y; ++r)
    for (int c = 0; c < squares_x; ++c)
      if ((r + c) % 2 == 0)
        cv::rectangle(img, cv::Rect(int((c + 1) * s), int((r + 1) * s), int(s), int(s)),
                      cv::Scalar(25), cv::FILLED);
  return img;
}

// Renders the board seen by a pinhole camera K (no distortion) at pose cam_from_board.
cv::Mat render_view(const cv::Mat& texture, const BoardSpec& board, const cv::Matx33d& K,
                    const cv::Matx33d& R, const cv::Vec3d& t, cv::Size size) {
  // image ~ K [r1 r2 t] (board mm) and board mm = (texture px / kPxPerMm) - 2 squares.
  const cv::Matx33d board_from_texture(1 / kPxPerMm, 0, -2 * board.square_mm, 0, 1 / kPxPerMm,
                                       -2 * board.square_mm, 0, 0, 1);
  const cv::Matx33d image_from_board(R(0, 0), R(0, 1), t[0], R(1, 0), R(1, 1), t[1], R(2, 0),
                                     R(2, 1), t[2]);
  const cv::Matx33d H = K * image_from_board * board_from_texture;
  cv::Mat out;
  cv::warpPerspective(texture, out, cv::Mat(H), size, cv::INTER_AREA, cv::BORDER_CONSTANT,
                      cv::Scalar(128));
  cv::GaussianBlur(out, out, cv::Size(0, 0), 0.7);
  return out;
}

cv::Matx33d rotation(double rx, double ry, double rz) {
  cv::Mat R;
  cv::Rodrigues(cv::Vec3d(rx, ry, rz), R);
  return cv::Matx33d(R);
}

TEST(BoardCalibration, RecoversAGeneratedRigsFocalLengthAndBaseline) {
  const BoardSpec board{{9, 6}, 25.0};
  const cv::Size size(640, 480);
  const cv::Matx33d K_left(800, 0, 320, 0, 800, 240, 0, 0, 1);
  const cv::Matx33d K_right(805, 0, 324, 0, 805, 236, 0, 0, 1);
  // The right camera 75 mm to the right, turned 1 degree: x_right = R x_left + T.
  const cv::Matx33d R_right_from_left = rotation(0.004, -0.017, 0.002);
  const cv::Vec3d C_right_in_left(75, 0.5, -0.3);
  const cv::Vec3d T = -(R_right_from_left * C_right_in_left);
  const cv::Mat texture = board_texture(board);
  cv::RNG rng(5);
  std::vector<std::vector<cv::Point2f>> left_views, right_views;
  for (int i = 0; i < 40 && left_views.size() < 18; ++i) {
    const cv::Matx33d R =
        rotation(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.3, 0.3));
    // Board centre ~ 100 x 62 mm from corner 0: place it in front of the rig.
    const cv::Vec3d center(rng.uniform(-120.0, 160.0), rng.uniform(-90.0, 90.0),
                           rng.uniform(450.0, 800.0));
    const cv::Vec3d t = center - R * cv::Vec3d(100, 62.5, 0);
    const cv::Mat left = render_view(texture, board, K_left, R, t, size);
    const cv::Mat right = render_view(texture, board, K_right, R_right_from_left * R,
                                      R_right_from_left * t + T, size);
    auto l = find_board_corners(left, board);
    auto r = find_board_corners(right, board);
    if (!l || !r) continue;
    left_views.push_back(*l);
    right_views.push_back(*r);
  }
  ASSERT_GE(left_views.size(), 12u);
  const StereoCalibrationReport report = calibrate_stereo(left_views, right_views, size, board);
  ASSERT_TRUE(report.ok) << report.reason;
  const StereoCalibration& c = report.calibration;
  EXPECT_NEAR(c.left_camera_matrix.at<double>(0, 0), 800, 800 * 0.005);
  EXPECT_NEAR(c.left_camera_matrix.at<double>(1, 1), 800, 800 * 0.005);
  EXPECT_NEAR(c.right_camera_matrix.at<double>(0, 0), 805, 805 * 0.005);
  EXPECT_NEAR(c.baseline(), cv::norm(C_right_in_left), 0.01 * cv::norm(C_right_in_left));
  EXPECT_LT(c.rms_pair_px, 0.3);
  EXPECT_LT(c.rms_left_px, 0.3);
  EXPECT_EQ(report.view_rms_left_px.size(), left_views.size());
  ASSERT_TRUE(c.has_rectification());
  // Rectified: P2(0,3) = -f' * B.
  EXPECT_NEAR(-c.right_projection.at<double>(0, 3) / c.right_projection.at<double>(0, 0),
              c.baseline(), 1e-6 * c.baseline());
  // The rectified images of a corner lie on one row.
  std::vector<cv::Point2f> l_rect, r_rect;
  cv::undistortPoints(left_views[0], l_rect, c.left_camera_matrix, c.left_distortion,
                      c.left_rectification, c.left_projection);
  cv::undistortPoints(right_views[0], r_rect, c.right_camera_matrix, c.right_distortion,
                      c.right_rectification, c.right_projection);
  for (size_t i = 0; i < l_rect.size(); ++i) EXPECT_NEAR(l_rect[i].y, r_rect[i].y, 0.5);
  Rectifier rectifier(c);
  cv::Mat a, b;
  rectifier.rectify(cv::Mat(size, CV_8U, cv::Scalar(1)), cv::Mat(size, CV_8U, cv::Scalar(1)), a, b);
  EXPECT_EQ(a.size(), size);
}

TEST(BoardCalibration, ReportsABoardThatIsNeverFound) {
  const BoardSpec board{{9, 6}, 25.0};
  EXPECT_FALSE(find_board_corners(cv::Mat(480, 640, CV_8U, cv::Scalar(128)), board));
  EXPECT_FALSE(find_board_corners(cv::Mat(), board));
  const CameraCalibrationReport report = calibrate_camera({}, {640, 480}, board);
  EXPECT_FALSE(report.ok);
  EXPECT_NE(report.reason.find("view"), std::string::npos);
  const StereoCalibrationReport pair = calibrate_stereo({{}}, {}, {640, 480}, board);
  EXPECT_FALSE(pair.ok);
}

TEST(BoardCalibration, OpenCvSampleStereoPairs) {
  const std::string dir = "/usr/share/doc/opencv-doc/examples/data/";
  if (!std::filesystem::exists(dir + "left01.jpg"))
    GTEST_SKIP() << "OpenCV's sample stereo pairs are absent (apt-get install opencv-doc)";
  const BoardSpec board{{9, 6}, 25.0};
  std::vector<std::vector<cv::Point2f>> left_views, right_views;
  cv::Size size;
  for (int i = 1; i <= 14; ++i) {
    char name[16];
    std::snprintf(name, sizeof name, "%02d.jpg", i);
    const cv::Mat l = cv::imread(dir + "left" + name), r = cv::imread(dir + "right" + name);
    if (l.empty() || r.empty()) continue;
    size = l.size();
    auto lc = find_board_corners(l, board), rc = find_board_corners(r, board);
    if (!lc || !rc) continue;
    left_views.push_back(*lc);
    right_views.push_back(*rc);
  }
  ASSERT_GE(left_views.size(), 10u);
  const StereoCalibrationReport report = calibrate_stereo(left_views, right_views, size, board);
  ASSERT_TRUE(report.ok) << report.reason;
  EXPECT_LT(report.calibration.rms_left_px, 0.5);
  EXPECT_LT(report.calibration.rms_right_px, 0.5);
  EXPECT_LT(report.calibration.rms_pair_px, 1.0);
  // OpenCV's sample rig: about 3.3 squares apart.
  EXPECT_NEAR(report.calibration.baseline() / board.square_mm, 3.3, 0.3);
}

}  // namespace
}  // namespace camruler::stereo
