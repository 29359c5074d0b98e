// Ultralytics' letterbox (ultralytics/data/augment.py LetterBox with auto=False, the setting
// used for ONNX models) and its inverse (ultralytics/utils/ops.py scale_boxes).
//
// An image of size (w, h) is scaled by gain = min(W / w, H / h) to (round(w * gain),
// round(h * gain)) with bilinear interpolation, then padded with 114 to the input size (W, H),
// centered: left = round(dw - 0.1), top = round(dh - 0.1) with dw, dh half the padding.
// A point maps as x_in_input = x_in_image * gain + left.
#pragma once

#include <opencv2/core.hpp>

namespace camruler::detect {

struct Letterbox {
  cv::Size image_size;   // original image, px
  cv::Size input_size;   // network input, px
  cv::Size scaled_size;  // the image after scaling, before padding
  double gain = 1;       // input px per image px
  int left = 0;          // padding columns left of the scaled image
  int top = 0;           // padding rows above the scaled image
};

// The letterbox geometry for an image of image_size fed to a network of input_size.
Letterbox letterbox_for(cv::Size image_size, cv::Size input_size);

// The letterboxed BGR image (CV_8UC3 of input_size), padding 114.
cv::Mat letterbox_image(const cv::Mat& bgr, const Letterbox& letterbox);

// A box in network input pixels mapped to original image pixels, clipped to the image
// (Ultralytics scale_boxes: subtract the padding, divide by the gain, clip).
cv::Rect2d image_from_input(const cv::Rect2d& box_in_input, const Letterbox& letterbox);

// The smallest network input for frames of frame_size at imgsz `long_side` (Ultralytics'
// LetterBox with auto=True, what its predictor uses for PyTorch models on video): the frame
// scaled so that its longer side is long_side, each side rounded up to a multiple of stride.
// 640x480 at 480 gives 480x384. Empty when a size is not positive.
cv::Size rect_input_size(cv::Size frame_size, int long_side, int stride = 32);

// A box in original image pixels mapped to network input pixels (the inverse, unclipped).
cv::Rect2d input_from_image(const cv::Rect2d& box_in_image, const Letterbox& letterbox);

}  // namespace camruler::detect
