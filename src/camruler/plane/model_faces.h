// Top faces and sides from a two-class segmentation model (M-Calib segments each object into its
// top face S_u and the rest S_l with a two-class Cascade Mask R-CNN; here a YOLOv8-seg export run
// by detect::YoloSegmenter): the model's instances become per-object top and side masks, which
// then go through the same E_u / E_l split, Algorithms 1 and 2 and cuboid fit as the model-free
// split (locate_objects with `model_faces`).
//
//   auto classes = camruler::plane::face_classes(segmenter->class_names(), {});
//   if (!classes) { /* the model's classes are not a top face and sides */ }
//   auto faces = camruler::plane::pair_faces(segmenter->segment(bgr), *classes, {});
//   auto report = camruler::plane::locate_objects(cal, bgr, {}, nullptr, &faces.objects);
//
// Pairing: a model gives the top face and the sides as separate instances (one per visible side
// face, or one for all of them); each side instance belongs to the top face it overlaps or
// touches most (pixels of the side within touch_px of the top). Where a side and its top overlap,
// the pixels stay with the top: S_u and S_l are disjoint.
#pragma once

#include "camruler/detect/yolo_segmenter.h"
#include "camruler/plane/board_calibration.h"
#include "camruler/plane/board_difference.h"
#include "camruler/plane/face_segmentation.h"

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

namespace camruler::plane {

struct ModelFacesOptions {
  // Class names (compared in lower case) of the top face and of the sides.
  std::vector<std::string> top_names = {"top", "top_face", "topface", "top face", "s_u", "upper"};
  std::vector<std::string> side_names = {"side", "sides", "side_face", "side faces",
                                         "s_l",  "lower", "side_faces"};
  int touch_px = 2;      // a side touches a top when within this many pixels of it
  int min_area_px = 30;  // smaller instances are ignored (specks)
};

// Which class ids of the model are the top face and the sides.
struct FaceClasses {
  int top = 0;
  int side = 1;
  bool by_name = false;  // false: the names are unknown and the model has two classes: 0 and 1
};

// From the model's class names: by name when one is a top name and another a side name, else
// ids 0 (top) and 1 (sides) for a two-class model; nullopt for any other model.
std::optional<FaceClasses> face_classes(const std::vector<std::string>& names,
                                        const ModelFacesOptions& options);

// One object: its top face and its sides, as masks over the same box.
struct ModelFaces {
  cv::Rect box_in_image;  // bounding box of the top and its sides
  cv::Mat top_mask;       // CV_8U, box-sized, 255 = S_u
  cv::Mat side_mask;      // CV_8U, box-sized, 255 = S_l (may be all 0: no visible side)
  float score = 0;        // the top face's detection score
  int side_instances = 0;
};

struct ModelFacesReport {
  std::vector<ModelFaces> objects;  // one per top-face instance, in the segmenter's order
  int unpaired_sides = 0;           // side instances touching no top (ignored)
};

ModelFacesReport pair_faces(const std::vector<detect::SegmentedDetection>& instances,
                            const FaceClasses& classes, const ModelFacesOptions& options);

// The object as locate_objects' finder gives it: silhouette = top + sides, its outer contour,
// and the flags (touching the image border; reaching past the board's squares).
FoundObject found_object_from_faces(const ModelFaces& faces, const PlaneCalibration& calibration);

// The model's split in place of segment_faces: E_u and E_l by split_edges; no visible side when
// the sides are smaller than options.min_side_fraction of the silhouette or give no edge.
FaceSegmentation face_segmentation_from_model(const ModelFaces& faces,
                                              const FaceSegmentationOptions& options);

}  // namespace camruler::plane
