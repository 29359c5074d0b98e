// `camruler measure` on small files that claim huge images: each is refused from its header with
// one sentence and exit code 3 (the time and memory this takes are shown by
// bench/hostile_inputs.sh; a test does not time).
#include "../../apps/camruler/exit_codes.h"
#include "../detect/cli_run.h"
#include "hostile_images.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace camruler::io {
namespace {

namespace fs = std::filesystem;

fs::path write_file(const std::string& name, const std::vector<uint8_t>& bytes) {
  const fs::path dir = fs::current_path() / "hostile_images_tmp";
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  return dir / name;
}

struct HostileFile {
  const char* name;
  std::vector<uint8_t> bytes;
  const char* words;  // in the one line on stderr
};

TEST(HostileImagesCli, EachIsRefusedWithOneSentenceAndExitCode3) {
  const HostileFile files[] = {
      {"fill_byte.jpg", testing::jpeg_claiming(32000, 32000),
       "the image is 32000x32000, over the limit of 200 megapixels"},
      {"tiny.jpg", testing::jpeg_claiming(14000, 14000), "the JPEG file is truncated"},
      {"one_colour.webp", testing::webp_of_one_colour(16383, 16383),
       "the image is 16383x16383, over the limit of 100 megapixels"},
      {"packbits.tiff", testing::tiff_of_one_value(12000, 12000),
       "the image is 12000x12000, over the limit of 100 megapixels"}};
  for (const HostileFile& f : files) {
    SCOPED_TRACE(f.name);
    const fs::path file = write_file(f.name, f.bytes);
    const detect::CliRun r = detect::run_camruler("measure '" + file.string() + "'");
    EXPECT_EQ(r.code, app::kExitInput);
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_NE(r.output.find(f.words), std::string::npos) << r.output;
  }
}

}  // namespace
}  // namespace camruler::io
