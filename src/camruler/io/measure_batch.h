// Several photos measured the way `camruler measure` measures them: in parallel over photos (one
// worker per detector, since a network is not safe to share between threads), each photo through
// measure_photo_file(), every result kept in its input order so the output does not depend on the
// number of workers.
//
//   MeasureBatchOptions batch;
//   batch.photo.measure.reference = *parse_reference_spec("letter");
//   for (const PhotoOutcome& o : measure_photos(paths, batch)) use(o);
#pragma once

#include "camruler/io/measure_photo.h"

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "camruler/detect/yolo_detector.h"

#include <memory>

namespace camruler::io {

struct MeasureBatchOptions {
  MeasurePhotoOptions photo;
  int jobs = 1;  // photos measured at once (at most one per photo)
  // One per worker when a model labels objects (then jobs is at most their number); empty: none.
  std::vector<detect::YoloDetector*> detectors;
  // Called after each photo with (photos done, photos in all), from the worker that finished it
  // (serialised: never two calls at once).
  std::function<void(size_t, size_t)> progress;
};

// What became of one photo: it could not be read (load_error), or its report, which may itself
// say the measurement failed (report.ok()).
struct PhotoOutcome {
  std::optional<LoadError> load_error;
  measure::MeasureReport report;
  // The decoded photo at the photo's own size (only with photo.keep_image and a readable photo).
  cv::Mat image;
  bool ok() const { return !load_error && report.ok(); }
  // One sentence naming the photo: the load error, or the measurement's failure.
  std::string error(const std::string& name) const;
};

std::vector<PhotoOutcome> measure_photos(const std::vector<std::string>& paths,
                                         const MeasureBatchOptions& options);

// One detector per worker of a batch of `photos` (a network is not safe to share between
// threads); empty with *error set when the model cannot be loaded.
std::vector<std::unique_ptr<detect::YoloDetector>> batch_detectors(const detect::YoloOptions& yolo,
                                                                   int jobs, size_t photos,
                                                                   std::string* error);

// How many workers a batch of `photos` runs on with `jobs` asked for and `detectors` given.
int batch_workers(int jobs, size_t photos, size_t detectors);

}  // namespace camruler::io
