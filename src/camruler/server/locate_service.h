// POST /api/locate: objects on a calibrated work plane (M-Calib, docs/WORKPLANE.md) in one photo
// taken by the calibrated camera, serialised exactly as `camruler locate --json` does (schema
// camruler.locate/1). The calibration is loaded once at start (`camruler serve --plane FILE`).
// With a photo of the empty cell (the multipart field 'background', or the one kept with the
// calibration by `plane calibrate --keep-background`), objects are found anywhere on the plane
// as what differs from it (plane/background_difference.h).
//
//   ServerHandlers handlers{.locate = make_locate_handler({.calibration = &cal})};
#pragma once

#include "camruler/plane/board_calibration.h"
#include "camruler/server/web_server.h"

#include <opencv2/core.hpp>

namespace camruler::detect {
class Detector;
}

namespace camruler::server {

struct LocateServiceOptions {
  plane::PlaneCalibration calibration;  // the work plane the photos are taken of
  // Optional model (not owned, outlives the server); calls into it are serialised.
  detect::Detector* detector = nullptr;
  double max_megapixels = 100.0;
  // The empty cell's photo used when a request sends none; when empty, the one named by
  // calibration.background (if any) is loaded by make_locate_handler.
  cv::Mat background;
};

// Fields: k (Algorithm 2's candidates, 0..10000, default 0 = all), anchor (top, half), cuboid
// (true, false), detector (auto, none, model), finder (auto, board, background: auto uses the
// background photo when there is one); file field 'background'. Unknown or bad fields give a 400
// naming the field; a photo of another size than the calibration's, or one where nothing can be
// located, a 422.
UploadHandler make_locate_handler(LocateServiceOptions options);

}  // namespace camruler::server
