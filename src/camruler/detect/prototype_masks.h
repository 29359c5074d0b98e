// Instance masks of a YOLOv8-seg model from its prototype masks and per-box mask coefficients
// (Ultralytics `ops.process_mask` with upsample=True, the path its predictor takes by default,
// then `ops.scale_image` back to the original image).
//
// A YOLOv8-seg export has two outputs: output0 [N, 4 + nc + nm, anchors] (cx, cy, w, h, nc class
// scores, then nm mask coefficients per anchor) and output1 [N, nm, H/4, W/4], the prototypes
// (nm = 32 in every Ultralytics model). One instance's mask, for a box in network input pixels:
//   1. p = sigmoid(sum_k coeffs[k] * protos[k])                           at prototype resolution
//   2. p = 0 outside the box scaled to prototype pixels (crop_mask: column r is kept when
//      x1 * mw / W <= r < x2 * mw / W, rows likewise)
//   3. bilinear upsampling to the network input W x H (align_corners=False, as F.interpolate)
//   4. the letterbox padding removed, the rest resized bilinearly to the original image
//   5. mask = p > 0.5
//
//   PrototypeTensor protos{proto_ptr, 32, 160, 160};
//   InstanceMask m = instance_mask_in_image(protos, coeffs, box_in_input, letterbox);
//   // m.mask (CV_8U, 255 inside) covers m.roi_in_image of the original image
//
// Why the sigmoid comes before the crop (Ultralytics 8.0-8.1; 8.2+ crops the logits and
// thresholds them at 0, which lets a mask reach up to half a prototype pixel, 2 input pixels,
// past its box where the object fills the box): the box stays the mask's limit. Steps 4-5 resize
// the probabilities, not a thresholded mask, so the outline stays sub-pixel smooth on large
// images; the padding removed is the one the letterbox added (scale_image recomputes it as
// int(pad), which can differ from it by one input pixel).
#pragma once

#include "camruler/detect/letterbox.h"

#include <opencv2/core.hpp>

namespace camruler::detect {

struct PrototypeTensor {
  const float* data = nullptr;  // [channels, height, width] row-major, this image only
  int channels = 0;             // nm
  int height = 0;               // H / 4 for Ultralytics models
  int width = 0;
};

// An instance mask in original image pixels: `mask` (CV_8U, 255 inside, 0 outside) covers
// `roi_in_image`; everything outside the roi is outside the mask. Empty roi: no mask.
struct InstanceMask {
  cv::Rect roi_in_image;
  cv::Mat mask;
  int area() const { return mask.empty() ? 0 : cv::countNonZero(mask); }
};

// Steps 1-2: the mask probability at prototype resolution (CV_32F, height x width), zero outside
// the box (network input pixels, x, y, w, h) scaled by the prototype/input size ratio.
cv::Mat mask_probability_in_prototypes(const PrototypeTensor& protos, const float* coeffs,
                                       const cv::Rect2d& box_in_input, cv::Size input_size);

// Steps 1-3: the probability at the network input (CV_32F, input_size), as process_mask with
// upsample=True gives before its threshold.
cv::Mat mask_probability_in_input(const PrototypeTensor& protos, const float* coeffs,
                                  const cv::Rect2d& box_in_input, cv::Size input_size);

// Steps 1-5 for the letterbox that made the network input; the roi is the box in the image
// grown by one prototype pixel and clipped to the image, so only that part is resampled.
InstanceMask instance_mask_in_image(const PrototypeTensor& protos, const float* coeffs,
                                    const cv::Rect2d& box_in_input, const Letterbox& letterbox);

// `roi` of cv::resize(src, dst, dst_size, 0, 0, cv::INTER_LINEAR) for a CV_32F src, computed
// for the roi only (the same sample positions (x + 0.5) * src / dst - 0.5, clamped at the
// borders); equal to cv::resize within float rounding. roi must lie inside dst_size.
cv::Mat resize_linear_roi(const cv::Mat& src, cv::Size dst_size, const cv::Rect& roi);

// The mask as a full image-sized CV_8U (255 inside), for callers that want one.
cv::Mat full_mask(const InstanceMask& mask, cv::Size image_size);

}  // namespace camruler::detect
