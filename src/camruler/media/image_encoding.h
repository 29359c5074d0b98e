// Writing images: cv::imencode and cv::imwrite with the same arguments and results, without
// linking OpenCV's imgcodecs (opencv_media.h says why).
//
//   media::write_image("annotated.png", bgr);                               // libpng, here
//   media::encode_image(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, 92}); // libjpeg, here
//
// JPEG (8-bit grey, BGR or BGRA; quality as the only parameter) is written by libjpeg with
// OpenCV's settings, so the bytes are the ones cv::imencode gives. PNG (8-bit grey, BGR or BGRA;
// compression level as the only parameter) is written by libpng. Anything else (other
// extensions, depths or parameters) goes through the OpenCV media plugin; false when that cannot
// be loaded (opencv_media_problem() says why).
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>  // OpenCV's flag and parameter ids only

#include <cstdint>
#include <string>
#include <vector>

namespace camruler::media {

// `extension` as cv::imencode's: ".jpg", ".png", ... (the leading dot optional).
bool encode_image(const std::string& extension, const cv::Mat& image, std::vector<uint8_t>& bytes,
                  const std::vector<int>& params = {});

// The format from the file name's extension, as cv::imwrite.
bool write_image(const std::string& path, const cv::Mat& image,
                 const std::vector<int>& params = {});

}  // namespace camruler::media
