#include "camruler/io/jpeg_decoder.h"

#include "camruler/io/exif_orientation.h"

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <cstring>

// libjpeg's headers need size_t and FILE declared first (above), and jerror.h needs jpeglib.h.
#include <jpeglib.h>

#include <jerror.h>

namespace camruler::io {
namespace {

// Progressive photos use about ten scans; a file with hundreds makes every scan a pass over the
// whole coefficient buffer, a way to spend minutes on a small file.
constexpr int kMaxScans = 100;

// libjpeg reports errors by calling error_exit, which must not return: it jumps back to the
// setjmp in the guarded step that called libjpeg. Everything the steps touch lives in this
// struct (owned by the caller's frame), so no object with a destructor is skipped by the jump.
struct Decoder {
  jpeg_decompress_struct cinfo{};
  jpeg_error_mgr err{};
  jpeg_progress_mgr progress{};
  std::jmp_buf jump{};
  char message[JMSG_LENGTH_MAX] = {};
  bool created = false;
  bool too_many_scans = false;
  // Set when the data runs out: libjpeg then feeds a fake end-of-image marker, and the entropy
  // decoder leaves every block after the bits it still holds at zero (grey).
  bool ran_out = false;
  bool out_of_bits = false;
  int scan_at_end = 0;
  unsigned imcu_row_at_end = 0;

  ~Decoder() {
    if (created) jpeg_destroy_decompress(&cinfo);
  }
};

Decoder& decoder_of(j_common_ptr cinfo) {
  return *static_cast<Decoder*>(cinfo->client_data);
}

void on_error(j_common_ptr cinfo) {
  Decoder& d = decoder_of(cinfo);
  (*cinfo->err->format_message)(cinfo, d.message);
  std::longjmp(d.jump, 1);
}

// Warnings (corrupt data, premature end) are counted by libjpeg; they are never printed.
void on_message(j_common_ptr cinfo, int level) {
  if (level >= 0) return;
  Decoder& d = decoder_of(cinfo);
  const int code = cinfo->err->msg_code;
  // The source runs dry a few bytes before the decoder has used the bits it read ahead; the
  // marker warning that follows is where blocks stop being decoded.
  const bool first_end = code == JWRN_JPEG_EOF && !d.ran_out;
  const bool bits_end = code == JWRN_HIT_MARKER && d.ran_out && !d.out_of_bits;
  if (first_end || bits_end) {
    d.ran_out = true;
    d.out_of_bits = bits_end;
    d.scan_at_end = d.cinfo.input_scan_number;
    d.imcu_row_at_end = d.cinfo.input_iMCU_row;
  }
  cinfo->err->num_warnings++;
}

void on_progress(j_common_ptr cinfo) {
  Decoder& d = decoder_of(cinfo);
  if (d.cinfo.input_scan_number > kMaxScans) {
    d.too_many_scans = true;
    std::snprintf(d.message, sizeof d.message, "more than %d progressive scans", kMaxScans);
    std::longjmp(d.jump, 1);
  }
}

// The guarded steps: each calls setjmp, then libjpeg; no local objects with destructors.
bool open_guarded(Decoder& d, std::span<const uint8_t> bytes) {
  d.cinfo.err = jpeg_std_error(&d.err);
  d.err.error_exit = on_error;
  d.err.emit_message = on_message;
  d.cinfo.client_data = &d;
  if (setjmp(d.jump)) return false;
  jpeg_create_decompress(&d.cinfo);
  d.created = true;
  d.cinfo.client_data = &d;  // jpeg_create_decompress clears the struct but keeps err
  d.progress.progress_monitor = on_progress;
  d.cinfo.progress = &d.progress;
  jpeg_mem_src(&d.cinfo, bytes.data(), static_cast<unsigned long>(bytes.size()));
  jpeg_save_markers(&d.cinfo, JPEG_APP0 + 1, 0xFFFF);
  jpeg_read_header(&d.cinfo, TRUE);
  return true;
}

bool decode_guarded(Decoder& d, int scale_denom, cv::Mat& stored) {
  if (setjmp(d.jump)) return false;
  d.cinfo.scale_num = 1;
  d.cinfo.scale_denom = static_cast<unsigned>(scale_denom);
  const bool cmyk = d.cinfo.jpeg_color_space == JCS_CMYK || d.cinfo.jpeg_color_space == JCS_YCCK;
  d.cinfo.out_color_space = cmyk ? JCS_CMYK : JCS_EXT_BGR;
  jpeg_start_decompress(&d.cinfo);
  stored.create(int(d.cinfo.output_height), int(d.cinfo.output_width), cmyk ? CV_8UC4 : CV_8UC3);
  while (d.cinfo.output_scanline < d.cinfo.output_height) {
    JSAMPROW row = stored.ptr<uint8_t>(int(d.cinfo.output_scanline));
    jpeg_read_scanlines(&d.cinfo, &row, 1);
  }
  return true;
}

// Adobe writes CMYK JPEGs inverted (255 = no ink); the same conversion as OpenCV's.
cv::Mat bgr_from_inverted_cmyk(const cv::Mat& cmyk) {
  cv::Mat bgr(cmyk.size(), CV_8UC3);
  for (int y = 0; y < cmyk.rows; ++y) {
    const uint8_t* in = cmyk.ptr<uint8_t>(y);
    uint8_t* out = bgr.ptr<uint8_t>(y);
    for (int x = 0; x < cmyk.cols; ++x, in += 4, out += 3) {
      const int k = in[3];
      out[2] = uint8_t(k - ((255 - in[0]) * k >> 8));
      out[1] = uint8_t(k - ((255 - in[1]) * k >> 8));
      out[0] = uint8_t(k - ((255 - in[2]) * k >> 8));
    }
  }
  return bgr;
}

LoadError failure(const Decoder& d, const char* during) {
  if (d.ran_out && !d.too_many_scans)
    return {LoadErrorKind::kTruncated, std::string("the JPEG file is truncated ") + during +
                                           " (incomplete download or copy); get the whole file"};
  return {LoadErrorKind::kNotAnImage,
          std::string("not a readable JPEG (") + d.message + "); re-save or re-export the photo"};
}

int orientation_of(const jpeg_decompress_struct& cinfo) {
  static const uint8_t kExif[6] = {'E', 'x', 'i', 'f', 0, 0};
  for (jpeg_saved_marker_ptr m = cinfo.marker_list; m; m = m->next)
    if (m->marker == JPEG_APP0 + 1 && m->data_length >= 6 && std::memcmp(m->data, kExif, 6) == 0)
      return exif_orientation({m->data, m->data_length});
  return 1;
}

long long min_huffman_bytes(const jpeg_decompress_struct& cinfo) {
  if (cinfo.arith_code) return 0;
  long long blocks = 0;
  for (int c = 0; c < cinfo.num_components; ++c)
    blocks += (long long)cinfo.comp_info[c].width_in_blocks * cinfo.comp_info[c].height_in_blocks;
  return blocks / 8;
}

// Rows of the output that the data reached before it ran out.
int rows_reached(const Decoder& d) {
  const auto& c = d.cinfo;
  const long long imcu_rows = (long long)c.max_v_samp_factor * DCTSIZE;
  const long long image_rows = (long long)d.imcu_row_at_end * imcu_rows;
  const long long out_rows = image_rows * c.output_height / std::max<long long>(1, c.image_height);
  return int(std::min<long long>(out_rows, c.output_height));
}

}  // namespace

std::variant<JpegHeader, LoadError> read_jpeg_header(std::span<const uint8_t> bytes) {
  Decoder d;
  if (bytes.empty() || !open_guarded(d, bytes)) return failure(d, "before the image data");
  JpegHeader header;
  header.width = int(d.cinfo.image_width);
  header.height = int(d.cinfo.image_height);
  header.components = d.cinfo.num_components;
  header.progressive = d.cinfo.progressive_mode;
  header.min_bytes = min_huffman_bytes(d.cinfo);
  return header;
}

std::variant<DecodedJpeg, LoadError> decode_jpeg(std::span<const uint8_t> bytes, int scale_denom) {
  Decoder d;
  if (bytes.empty() || !open_guarded(d, bytes)) return failure(d, "before the image data");
  DecodedJpeg out;
  out.orientation = orientation_of(d.cinfo);
  cv::Mat stored;
  if (!decode_guarded(d, scale_denom == 2 ? 2 : 1, stored)) return failure(d, "in the image data");
  out.bgr = stored.channels() == 4 ? bgr_from_inverted_cmyk(stored) : stored;
  out.truncated = d.ran_out;
  out.rows_with_data = out.bgr.rows;
  if (d.ran_out) {
    // A progressive file that ended after its first scan still has every block's average.
    out.detail_reduced = d.cinfo.progressive_mode && d.scan_at_end > 1;
    if (!out.detail_reduced) out.rows_with_data = rows_reached(d);
    if (out.rows_with_data == 0)
      return LoadError{LoadErrorKind::kTruncated,
                       "the JPEG file is truncated before its first row of pixels (incomplete "
                       "download or copy); get the whole file"};
  }
  return out;
}

}  // namespace camruler::io
