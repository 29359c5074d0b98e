// POST /api/locate: objects on a calibrated work plane (M-Calib, docs/WORKPLANE.md) in one photo
// taken by the calibrated camera, serialised exactly as `camruler locate --json` does (schema
// camruler.locate/1). The calibration is loaded once at start (`camruler serve --plane FILE`).
//
//   ServerHandlers handlers{.locate = make_locate_handler({.calibration = &cal})};
#pragma once

#include "camruler/plane/board_calibration.h"
#include "camruler/server/web_server.h"

namespace camruler::detect {
class Detector;
}

namespace camruler::server {

struct LocateServiceOptions {
  plane::PlaneCalibration calibration;  // the work plane the photos are taken of
  // Optional model (not owned, outlives the server); calls into it are serialised.
  detect::Detector* detector = nullptr;
  double max_megapixels = 100.0;
};

// Fields: k (Algorithm 2's candidates, 1..10000, default 200), anchor (top, half), cuboid
// (true, false), detector (auto, none, model). Unknown or bad fields give a 400 naming the field;
// a photo of another size than the calibration's, or one where nothing can be located, a 422.
UploadHandler make_locate_handler(LocateServiceOptions options);

}  // namespace camruler::server
