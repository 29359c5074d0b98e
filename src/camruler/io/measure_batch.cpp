#include "camruler/io/measure_batch.h"

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>

namespace camruler::io {
namespace {

PhotoOutcome outcome_of(std::variant<PhotoMeasurement, LoadError> measured) {
  PhotoOutcome out;
  if (auto* e = std::get_if<LoadError>(&measured)) {
    out.load_error = std::move(*e);
    return out;
  }
  PhotoMeasurement& m = std::get<PhotoMeasurement>(measured);
  out.report = std::move(m.report);
  // Outlines are in the photo's pixels: drawing needs an image of that size.
  if (m.reduction != 1 && !m.image.empty())
    cv::resize(m.image, out.image, m.original_size, 0, 0, cv::INTER_LINEAR);
  else
    out.image = std::move(m.image);
  return out;
}

}  // namespace

std::string PhotoOutcome::error(const std::string& name) const {
  if (load_error) return load_error->message;
  if (!report.ok()) return name + ": " + report.message;
  return {};
}

int batch_workers(int jobs, size_t photos, size_t detectors) {
  size_t workers = std::min<size_t>(std::max(1, jobs), std::max<size_t>(1, photos));
  if (detectors > 0) workers = std::min(workers, detectors);
  return int(workers);
}

std::vector<std::unique_ptr<detect::YoloDetector>> batch_detectors(const detect::YoloOptions& yolo,
                                                                   int jobs, size_t photos,
                                                                   std::string* error) {
  std::vector<std::unique_ptr<detect::YoloDetector>> detectors;
  for (int t = 0; t < batch_workers(jobs, photos, 0); ++t) {
    auto d = detect::YoloDetector::create(yolo, error);
    if (!d) return {};
    detectors.push_back(std::move(d));
  }
  return detectors;
}

std::vector<PhotoOutcome> measure_photos(const std::vector<std::string>& paths,
                                         const MeasureBatchOptions& options) {
  const size_t n = paths.size();
  std::vector<PhotoOutcome> outcomes(n);
  const int jobs = batch_workers(options.jobs, n, options.detectors.size());
  std::atomic<size_t> next{0}, done{0};
  std::mutex progress_mutex;
  if (jobs > 1) cv::setNumThreads(1);  // parallel over photos instead of inside each
  auto worker = [&](int slot) {
    MeasurePhotoOptions local = options.photo;
    if (!options.detectors.empty()) local.measure.detector = options.detectors[slot];
    for (size_t i; (i = next++) < n;) {
      outcomes[i] = outcome_of(measure_photo_file(paths[i], local));
      const size_t d = ++done;
      if (options.progress) {
        std::lock_guard lock(progress_mutex);
        options.progress(d, n);
      }
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < jobs; ++t) threads.emplace_back(worker, t);
  worker(0);
  for (auto& t : threads) t.join();
  return outcomes;
}

}  // namespace camruler::io
