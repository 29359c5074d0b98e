// M-Calib localization on a calibrated work plane: per object, the naive centre (silhouette
// centre mapped to the plane), the paper's corrected centre (top face shifted by V_ul from
// Algorithms 1 and 2) and, with the camera pose, a fitted cuboid's centre and size.
//
//   auto cal = camruler::io::load_plane_calibration("plane.yaml");   // or plane::calibrate_board
//   camruler::plane::LocateReport report = camruler::plane::locate_objects(*cal, bgr, {});
//   for (const auto& o : report.objects) use(o.corrected_center_mm.value_or(o.naive_center_mm));
//
// The one library call behind `camruler locate` and the web app's POST /api/locate.
#pragma once

#include "camruler/detect/detector.h"
#include "camruler/plane/background_difference.h"
#include "camruler/plane/board_calibration.h"
#include "camruler/plane/board_difference.h"
#include "camruler/plane/cuboid_fit.h"
#include "camruler/plane/face_segmentation.h"
#include "camruler/plane/height_from_edges.h"
#include "camruler/plane/model_faces.h"

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

namespace camruler::plane {

// Where the paper's uniform shift is applied. The issue summarises M-Calib as "the top-face
// centre shifted by half of V_ul"; for a box, the image of its footprint centre is roughly the
// top face shifted by all of V_ul, and the silhouette's centre (top and sides together, what a
// detection box gives) shifted by half of it. Neither is exact under perspective (the image of
// the height changes across the box). kSilhouetteHalf (default) is the literal reading with the
// silhouette centre; kTopFace shifts the top face's outline by V_ul and takes its centroid on the
// plane. On generated scenes the first is the better (1.19 against 1.45 mm, seeds 1-20).
enum class CorrectionAnchor { kTopFace, kSilhouetteHalf };

struct LocateOptions {
  BoardDifferenceOptions finding;  // finding.remove_shadows also switches the background's off
  BackgroundDifferenceOptions background;
  FaceSegmentationOptions faces;
  // Algorithm 2's number of candidate ends; 0: all of E_l. The paper's small neighbourhood
  // (e.g. 200) fails when Algorithm 1's nearest E_l point lies on a side's outer edge rather
  // than below the start (a narrow side beside a wide one): the true end is then out of reach.
  int k = 0;
  EdgeHeightOptions height;
  // Height for the pose-corrected centre: from the edges (default) or from V_ul alone.
  bool height_from_edges = true;
  CorrectionAnchor anchor = CorrectionAnchor::kSilhouetteHalf;
  bool fit_cuboid = true;  // needs a camera pose (given intrinsics, or estimated from the board)
  CuboidFitOptions cuboid;
};

struct LocatedObject {
  int id = 0;
  cv::Rect box_in_image;
  std::string class_name = "object";
  float score = 1;                                  // the detector's, 1 without a detector
  std::vector<cv::Point> silhouette;                // image pixels
  std::vector<cv::Point> top_face;                  // S_u's outline, image pixels
  std::vector<cv::Point2d> upper_edge, lower_edge;  // E_u, E_l
  cv::Point2d naive_center_in_image;
  cv::Point2d naive_center_mm;  // silhouette centre mapped to the plane
  cv::Point2d box_center_mm;    // detection box centre mapped to the plane
  cv::Point2d ratio_center_mm;  // the paper's P_r = (P - O_r) r of the silhouette centre
  std::optional<cv::Point2d> shift_start_in_image, shift_end_in_image;  // V_ul
  std::optional<cv::Point2d> corrected_center_in_image;                 // of the uniform shift
  // The paper's method literally: the top face shifted uniformly by V_ul (see CorrectionAnchor).
  std::optional<cv::Point2d> uniform_shift_center_mm;
  // With the camera pose: the height read from the edges (height_from_edges: E_u's feet brought
  // onto E_l along each point's own vertical; V_ul's height when that fails), and the top face's
  // outline, brought down from that height by the pose, gives the footprint; exact under
  // perspective, where a uniform shift is not (a vertical edge's image length changes across the
  // image by tens of percent at 20-40 degrees of tilt).
  std::optional<cv::Point2d> corrected_pose_center_mm;
  // M-Calib's corrected centre: corrected_pose_center_mm when the pose is known, else the
  // uniform shift; corrected_method says which ("pose-height" or "uniform-shift").
  std::optional<cv::Point2d> corrected_center_mm;
  std::string corrected_method;
  std::optional<double> height_from_shift_mm;  // V_ul read as a vertical (its start on the top)
  std::optional<double> height_from_edges_mm;  // height_from_edges
  std::optional<Cuboid> cuboid;
  double cuboid_rms_px = 0;
  bool reliable = true;
  std::vector<std::string> warnings;
};

struct LocateTimings {
  double find_ms = 0, segment_ms = 0, correct_ms = 0, cuboid_ms = 0, total_ms = 0;
};

struct LocateReport {
  std::string reason;  // empty when the image could be processed
  std::vector<LocatedObject> objects;
  bool pose_known = false;
  bool pose_from_given_intrinsics = false;
  // "board-difference", "background-difference", "detector" or "segmentation-model"
  std::string object_finder = "board-difference";
  std::string note;  // a sentence about the whole photo when there is one (e.g. nothing can differ)
  LocateTimings timings;
  bool ok() const { return reason.empty(); }
};

// `detections` (optional): boxes from a detector; each object's mask is then found inside its box.
// `model_faces` (optional): each object's top face and sides from a two-class segmentation model
// (model_faces.h); they replace the object finding and the model-free face split.
LocateReport locate_objects(const PlaneCalibration& calibration, const cv::Mat& bgr,
                            const LocateOptions& options,
                            const std::vector<detect::Detection>* detections = nullptr,
                            const std::vector<ModelFaces>* model_faces = nullptr);

// Objects found as what differs from `empty`, a photo of the same cell without them taken by the
// same fixed camera (background_difference.h): anywhere on the plane, on the board or off it;
// then the same steps as locate_objects. The light may differ between the two photos.
LocateReport locate_objects_against_background(const PlaneCalibration& calibration,
                                               const cv::Mat& bgr, const cv::Mat& empty,
                                               const LocateOptions& options);

// Height (mm) of the point seen at `top_px` standing vertically above the plane point seen at
// `bottom_px` (least squares along the vertical's image line); needs the pose.
std::optional<double> height_from_vertical(const PlaneCalibration& calibration,
                                           const cv::Point2d& bottom_px, const cv::Point2d& top_px);

// Ray through `pixel` meets the plane raised by height_mm (towards the camera); needs the pose.
std::optional<cv::Point2d> plane_point_at_height(const PlaneCalibration& calibration,
                                                 const cv::Point2d& pixel, double height_mm);

}  // namespace camruler::plane
