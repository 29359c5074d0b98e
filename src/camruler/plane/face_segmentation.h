// Model-free split of an object's silhouette into its top face S_u and the rest S_l (the visible
// sides), and the two edges of M-Calib: E_u, where the top face meets the sides, and E_l, where
// the sides meet the plane. The method is the solid layer's (solid/face_segmentation.h, shared
// with `camruler measure`); these are its work-plane names.
#pragma once

#include "camruler/solid/face_segmentation.h"

namespace camruler::plane {

using FaceSegmentationOptions = solid::FaceSegmentationOptions;
using FaceSegmentation = solid::FaceSegmentation;

// segment_faces(bgr_roi, mask, offset, up_in_image, options) and
// split_edges(top_mask, side_mask, offset, upper_edge, lower_edge): see the solid layer's header.
using solid::segment_faces;
using solid::split_edges;

}  // namespace camruler::plane
