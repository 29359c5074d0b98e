#include "camruler/io/image_loader.h"

#include "camruler/io/exif_orientation.h"
#include "camruler/io/image_admission.h"
#include "camruler/io/jpeg_decoder.h"

#include "camruler/media/image_decoding.h"
#include "camruler/media/opencv_media_loader.h"
#include "camruler/media/png_decoder.h"
#include "camruler/media/webp_decoder.h"

#include <algorithm>
#include <fstream>

namespace camruler::io {
namespace {

AdmissionPolicy policy_of(const LoadOptions& options) {
  AdmissionPolicy policy;
  policy.formats = options.formats;
  policy.max_megapixels_jpeg = options.max_megapixels;
  policy.max_megapixels_other = options.max_megapixels_other_formats;
  return policy;
}

std::string truncation_note(const DecodedJpeg& jpeg, int reduction) {
  if (jpeg.detail_reduced)
    return "the file is truncated: the photo is decoded with less detail than it was taken with";
  const int missing = (jpeg.bgr.rows - jpeg.rows_with_data) * reduction;
  return std::string("the file is truncated: the ") + edge_of_last_stored_rows(jpeg.orientation) +
         " " + std::to_string(missing) + " pixels of the photo are missing (shown grey)";
}

std::variant<LoadedImage, LoadError> decode_jpeg_image(const std::vector<uint8_t>& bytes,
                                                       const std::string& name,
                                                       const ImageHeader& header, int reduction) {
  auto decoded = decode_jpeg(bytes, reduction);
  if (auto* e = std::get_if<LoadError>(&decoded))
    return LoadError{e->status, name + ": " + e->message};
  const DecodedJpeg& jpeg = std::get<DecodedJpeg>(decoded);
  LoadedImage out;
  out.bgr = apply_exif_orientation(jpeg.bgr, jpeg.orientation);
  out.reduction = reduction;
  out.original_size =
      oriented_size(cv::Size(int(header.width), int(header.height)), jpeg.orientation);
  out.truncated = jpeg.truncated;
  if (jpeg.truncated) out.truncation_note = truncation_note(jpeg, reduction);
  return out;
}

std::variant<LoadedImage, LoadError> decode_with_plugin(const std::vector<uint8_t>& bytes,
                                                        const std::string& name,
                                                        const ImageHeader& header) {
  const cv::Mat image = media::decode_image(bytes, cv::IMREAD_COLOR);
  if (image.empty() && !media::opencv_media_problem().empty())
    return LoadError{LoadErrorKind::kNotAnImage, name + ": " + media::opencv_media_problem()};
  if (image.empty())
    return LoadError{LoadErrorKind::kNotAnImage, name + ": not a readable " +
                                                     format_name(header.format) +
                                                     " image; re-save or re-export it"};
  return LoadedImage{image, 1, image.size(), false, ""};
}

// PNG and WebP by libpng and libwebp themselves (media/png_decoder.h, webp_decoder.h): the same
// pixels as OpenCV's decoders, without loading OpenCV's imgcodecs.
std::variant<LoadedImage, LoadError> decode_directly(const std::vector<uint8_t>& bytes,
                                                     const std::string& name,
                                                     const ImageHeader& header) {
  const cv::Mat image =
      header.format == ImageFormat::kPng ? media::decode_png(bytes) : media::decode_webp(bytes);
  if (image.empty())
    return LoadError{LoadErrorKind::kNotAnImage, name + ": not a readable " +
                                                     format_name(header.format) +
                                                     " image; re-save or re-export it"};
  return LoadedImage{image, 1, image.size(), false, ""};
}

std::variant<LoadedImage, LoadError> decode_admitted(const std::vector<uint8_t>& bytes,
                                                     const std::string& name,
                                                     const LoadOptions& options) {
  auto admitted = admit_image(bytes, name, policy_of(options));
  if (auto* e = std::get_if<LoadError>(&admitted)) return *e;
  const ImageHeader& header = std::get<ImageHeader>(admitted);
  if (header.format == ImageFormat::kPng || header.format == ImageFormat::kWebp)
    return decode_directly(bytes, name, header);
  if (header.format != ImageFormat::kJpeg) return decode_with_plugin(bytes, name, header);
  const bool reduce =
      options.reduce_above_megapixels > 0 &&
      double(header.width) * double(header.height) > options.reduce_above_megapixels * 1e6;
  return decode_jpeg_image(bytes, name, header, reduce ? 2 : 1);
}

// The whole file, up to 4 bytes per pixel of the larger limit (an uncompressed BMP at the limit
// needs 3), so that a huge file is refused before it is read.
std::variant<std::vector<uint8_t>, LoadError> read_file(const std::string& path,
                                                        const LoadOptions& options) {
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  if (!file)
    return LoadError{LoadErrorKind::kNotFound, path + ": cannot open the file; check the path"};
  const std::streamoff size = file.tellg();
  const double max_bytes =
      4e6 * std::max(options.max_megapixels, options.max_megapixels_other_formats) + 65536;
  if (size < 0 || double(size) > max_bytes)
    return LoadError{LoadErrorKind::kTooLarge,
                     path + ": the file is " + std::to_string(size / 1000000) +
                         " MB, larger than any image camruler accepts; downscale it first"};
  std::vector<uint8_t> bytes(static_cast<size_t>(size));
  file.seekg(0);
  if (!file.read(reinterpret_cast<char*>(bytes.data()), size))
    return LoadError{LoadErrorKind::kNotFound, path + ": cannot read the file; check the path"};
  return bytes;
}

std::variant<cv::Mat, LoadError> image_only(std::variant<LoadedImage, LoadError> loaded) {
  if (auto* e = std::get_if<LoadError>(&loaded)) return *e;
  return std::get<LoadedImage>(loaded).bgr;
}

}  // namespace

std::variant<LoadedImage, LoadError> decode_image_reduced(const std::vector<uint8_t>& bytes,
                                                          const std::string& name,
                                                          const LoadOptions& options) {
  return decode_admitted(bytes, name, options);
}

std::variant<LoadedImage, LoadError> load_image_reduced(const std::string& path,
                                                        const LoadOptions& options) {
  auto bytes = read_file(path, options);
  if (auto* e = std::get_if<LoadError>(&bytes)) return *e;
  return decode_admitted(std::get<std::vector<uint8_t>>(bytes), path, options);
}

std::variant<cv::Mat, LoadError> decode_image(const std::vector<uint8_t>& bytes,
                                              const std::string& name, const LoadOptions& options) {
  LoadOptions full = options;
  full.reduce_above_megapixels = 0;
  return image_only(decode_admitted(bytes, name, full));
}

std::variant<cv::Mat, LoadError> load_image(const std::string& path, const LoadOptions& options) {
  LoadOptions full = options;
  full.reduce_above_megapixels = 0;
  return image_only(load_image_reduced(path, full));
}

}  // namespace camruler::io
