#include "camruler/io/measure_photo.h"

#include "camruler/io/exif_focal.h"

#include <fstream>
#include <iterator>

namespace camruler::io {

std::variant<PhotoMeasurement, LoadError> measure_photo(const std::vector<uint8_t>& bytes,
                                                        const std::string& name,
                                                        const MeasurePhotoOptions& options) {
  LoadOptions load;
  load.max_megapixels = options.max_megapixels;
  if (!options.full_resolution) load.reduce_above_megapixels = kReduceAboveMegapixels;
  auto loaded = decode_image_reduced(bytes, name, load);
  if (auto* error = std::get_if<LoadError>(&loaded)) return *error;
  LoadedImage& image = std::get<LoadedImage>(loaded);

  measure::MeasureOptions measure = options.measure;
  measure::scale_option_pixels(measure, 1.0 / image.reduction);
  std::optional<ExifFocal> exif;
  if (measure.object_height_mm && !measure.focal_px) {
    exif = exif_focal_from_bytes(bytes, image.original_size);
    if (exif) measure.focal_px = exif->focal_px / image.reduction;
  }
  PhotoMeasurement result;
  result.report = measure::measure_image(image.bgr, measure);
  measure::scale_report_pixels(result.report, image.reduction, image.original_size);
  if (exif) result.report.notes.push_back(exif_focal_note(*exif));
  result.report.image_truncated = image.truncated;
  if (image.truncated) result.report.notes.push_back(image.truncation_note);
  if (image.reduction != 1)
    result.report.notes.push_back(
        "measured on the photo decoded at half size (over 8 megapixels); full resolution "
        "(--full-resolution) uses every pixel");
  result.reduction = image.reduction;
  result.original_size = image.original_size;
  if (options.keep_image) result.image = std::move(image.bgr);
  return result;
}

std::variant<PhotoMeasurement, LoadError> measure_photo_file(const std::string& path,
                                                             const MeasurePhotoOptions& options) {
  std::ifstream file(path, std::ios::binary);
  if (!file)
    return LoadError{LoadErrorKind::kNotFound, path + ": cannot open the file; check the path"};
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(file)),
                                   std::istreambuf_iterator<char>());
  return measure_photo(bytes, path, options);
}

}  // namespace camruler::io
