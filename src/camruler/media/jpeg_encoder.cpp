#include "camruler/media/jpeg_encoder.h"

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>

// libjpeg's header needs size_t and FILE declared first (above).
#include <jpeglib.h>

namespace camruler::media {
namespace {

// libjpeg reports errors through error_exit, which must not return: it jumps back to the setjmp
// in encode_guarded. Everything libjpeg touches lives here, so the jump skips no destructor.
struct Encoder {
  jpeg_compress_struct cinfo{};
  jpeg_error_mgr err{};
  std::jmp_buf jump{};
  unsigned char* out = nullptr;  // malloc'ed by libjpeg's memory destination
  unsigned long out_size = 0;
  bool created = false;

  ~Encoder() {
    if (created) jpeg_destroy_compress(&cinfo);
    std::free(out);
  }
};

void on_error(j_common_ptr cinfo) {
  std::longjmp(static_cast<Encoder*>(cinfo->client_data)->jump, 1);
}

J_COLOR_SPACE color_space_of(int channels) {
  if (channels == 1) return JCS_GRAYSCALE;
  return channels == 3 ? JCS_EXT_BGR : JCS_EXT_BGRX;
}

bool encode_guarded(Encoder& e, const cv::Mat& image, int quality) {
  e.cinfo.err = jpeg_std_error(&e.err);
  e.err.error_exit = on_error;
  e.cinfo.client_data = &e;
  if (setjmp(e.jump)) return false;
  jpeg_create_compress(&e.cinfo);
  e.created = true;
  e.cinfo.client_data = &e;
  jpeg_mem_dest(&e.cinfo, &e.out, &e.out_size);
  e.cinfo.image_width = JDIMENSION(image.cols);
  e.cinfo.image_height = JDIMENSION(image.rows);
  // The colour channels are encoded as OpenCV encodes them: three components (alpha dropped).
  e.cinfo.input_components = image.channels() == 1 ? 1 : image.channels();
  e.cinfo.in_color_space = color_space_of(image.channels());
  jpeg_set_defaults(&e.cinfo);
  jpeg_set_quality(&e.cinfo, quality, TRUE);
  jpeg_start_compress(&e.cinfo, TRUE);
  while (e.cinfo.next_scanline < e.cinfo.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(image.ptr<uint8_t>(int(e.cinfo.next_scanline)));
    jpeg_write_scanlines(&e.cinfo, &row, 1);
  }
  jpeg_finish_compress(&e.cinfo);
  return true;
}

}  // namespace

std::optional<std::vector<uint8_t>> encode_jpeg(const cv::Mat& image, int quality) {
  const int channels = image.channels();
  if (image.empty() || image.depth() != CV_8U || (channels != 1 && channels != 3 && channels != 4))
    return std::nullopt;
  Encoder e;
  if (!encode_guarded(e, image, std::clamp(quality, 0, 100))) return std::nullopt;
  return std::vector<uint8_t>(e.out, e.out + e.out_size);
}

}  // namespace camruler::media
