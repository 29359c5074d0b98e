// `camruler measure` on bad input: every mistake gives exactly one sentence on stderr (no crash,
// no exception text, no stack trace) and the exit code documented in docs/CLI.md. Each run is
// wrapped in `timeout 60`, so a hang fails the test (exit 124) instead of stalling it.
#include "../../apps/camruler/exit_codes.h"
#include "camruler/synth/scene.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <sys/wait.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using namespace camruler;
using namespace camruler::app;

struct RunResult {
  int code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// A fresh folder per test under the build tree (tests run from the build directory).
fs::path temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::current_path() / "cli_test_tmp" / info->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

RunResult run(const fs::path& dir, const std::string& args) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = "cd '" + dir.string() + "' && timeout 60 '" CAMRULER_BINARY "' " + args +
                          " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

// Exactly one line of text, without the marks of an uncaught exception.
void expect_one_sentence(const std::string& err) {
  SCOPED_TRACE("stderr: " + err);
  ASSERT_FALSE(err.empty());
  EXPECT_EQ(err.back(), '\n');
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1);
  for (const char* bad : {"terminate", "what()", "Aborted", "Segmentation", "core dumped",
                          "std::", "cv::Exception", "internal error", "#0 "})
    EXPECT_EQ(err.find(bad), std::string::npos) << bad;
}

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream f(p, std::ios::binary);
  f << bytes;
}

// A4 sheet centred on the world origin (yaw 0), camera about 600 mm above it.
synth::SceneSpec a4_scene() {
  synth::SceneSpec spec;
  synth::SheetPlacement sheet;
  sheet.corner_in_world = {-105, -148.5};
  spec.sheets.push_back(sheet);
  spec.camera = synth::look_at({30, -40, 600}, {0, 0, 0}, 0.1, 1400, 1600, 1200);
  synth::FlatObject card;
  card.kind = "rectangle";
  card.outline_in_world = {{-42.8, -27}, {42.8, -27}, {42.8, 27}, {-42.8, 27}};
  spec.flat_objects.push_back(card);
  return spec;
}

void write_scene(const synth::SceneSpec& spec, const fs::path& p) {
  const synth::RenderedScene scene = synth::render_scene(spec);
  ASSERT_TRUE(cv::imwrite(p.string(), scene.bgr));
}

TEST(CliMeasureBadInput, GoodImageMeasures) {
  const fs::path dir = temp_dir();
  write_scene(a4_scene(), dir / "good.png");
  const RunResult r = run(dir, "measure good.png");
  EXPECT_EQ(r.code, kExitOk) << r.err;
  EXPECT_NE(r.out.find("good.png: a4 found"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 object(s)"), std::string::npos) << r.out;
}

TEST(CliMeasureBadInput, MissingFile) {
  const fs::path dir = temp_dir();
  const RunResult r = run(dir, "measure no_such_photo.jpg");
  EXPECT_EQ(r.code, kExitInput);
  expect_one_sentence(r.err);
  EXPECT_NE(r.err.find("no_such_photo.jpg"), std::string::npos);
}

TEST(CliMeasureBadInput, EmptyFile) {
  const fs::path dir = temp_dir();
  write_bytes(dir / "empty.jpg", "");
  const RunResult r = run(dir, "measure empty.jpg");
  EXPECT_EQ(r.code, kExitInput);
  expect_one_sentence(r.err);
  EXPECT_NE(r.err.find("empty"), std::string::npos);
}

TEST(CliMeasureBadInput, TruncatedJpeg) {
  const fs::path dir = temp_dir();
  const synth::RenderedScene scene = synth::render_scene(a4_scene());
  ASSERT_GT(scene.jpeg.size(), 1000u);
  // Cut after the header: a file that lost most of its data (one cut in the middle decodes,
  // its missing part grey, and is measured).
  write_bytes(dir / "cut.jpg", std::string(scene.jpeg.begin(), scene.jpeg.begin() + 1000));
  const RunResult r = run(dir, "measure cut.jpg");
  EXPECT_EQ(r.code, kExitInput);
  expect_one_sentence(r.err);
  EXPECT_NE(r.err.find("truncated"), std::string::npos);
}

TEST(CliMeasureBadInput, TextFileNamedJpg) {
  const fs::path dir = temp_dir();
  write_bytes(dir / "notes.jpg", "shopping list: milk, eggs\n");
  const RunResult r = run(dir, "measure notes.jpg");
  EXPECT_EQ(r.code, kExitInput);
  expect_one_sentence(r.err);
  EXPECT_NE(r.err.find("not a readable image"), std::string::npos);
}

TEST(CliMeasureBadInput, OverTwoHundredMegapixels) {
  const fs::path dir = temp_dir();
  // PNG signature and an IHDR chunk claiming 20000 x 20000 (400 MP), no pixel data: the loader
  // must refuse it from the header instead of allocating 1.2 GB.
  std::string png("\x89PNG\r\n\x1a\n", 8);
  png += std::string("\x00\x00\x00\x0d", 4) + "IHDR";
  png += std::string("\x00\x00\x4e\x20\x00\x00\x4e\x20\x08\x02\x00\x00\x00", 13);
  png += std::string("\x6c\x12\xd1\x6e", 4);  // the chunk's CRC: libpng checks it
  write_bytes(dir / "huge.png", png);
  const RunResult r = run(dir, "measure huge.png");
  EXPECT_EQ(r.code, kExitInput);
  expect_one_sentence(r.err);
  EXPECT_NE(r.err.find("20000x20000"), std::string::npos);
  EXPECT_NE(r.err.find("megapixels"), std::string::npos);
}

TEST(CliMeasureBadInput, NoSheet) {
  const fs::path dir = temp_dir();
  synth::SceneSpec spec = a4_scene();
  spec.sheets.clear();
  spec.flat_objects.clear();
  write_scene(spec, dir / "table.png");
  const RunResult r = run(dir, "measure table.png");
  EXPECT_EQ(r.code, kExitNoReference);
  expect_one_sentence(r.err);
}

TEST(CliMeasureBadInput, SheetCutOffByImageEdge) {
  const fs::path dir = temp_dir();
  synth::SceneSpec spec = a4_scene();
  // 450 mm above a point 100 mm off the sheet centre: about 190 mm of the table above and below
  // the image centre are in view, so the sheet's far end (148.5 mm from its centre) is cut off.
  spec.camera = synth::look_at({0, 100, 450}, {0, 100, 0}, 0, 1400, 1600, 1200);
  write_scene(spec, dir / "cut_sheet.png");
  const RunResult r = run(dir, "measure cut_sheet.png");
  EXPECT_EQ(r.code, kExitNoReference);
  expect_one_sentence(r.err);
}

TEST(CliMeasureBadInput, TwoSheets) {
  const fs::path dir = temp_dir();
  synth::SceneSpec spec = a4_scene();
  spec.flat_objects.clear();
  synth::SheetPlacement second = spec.sheets[0];
  second.corner_in_world = {145, -148.5};
  spec.sheets.push_back(second);
  spec.camera = synth::look_at({125, -20, 750}, {125, 0, 0}, 0, 1400, 1600, 1200);
  write_scene(spec, dir / "two.png");
  const RunResult r = run(dir, "measure two.png");
  EXPECT_EQ(r.code, kExitAmbiguous);
  expect_one_sentence(r.err);
}

TEST(CliMeasureBadInput, ObjectLargerThanTheSheet) {
  const fs::path dir = temp_dir();
  synth::SceneSpec spec = a4_scene();
  // A dark 260 x 250 mm board across the sheet: only a 60 mm strip at the sheet's top end stays
  // bare; all four sides are mostly covered.
  spec.flat_objects[0].outline_in_world = {{-130, -160}, {130, -160}, {130, 90}, {-130, 90}};
  write_scene(spec, dir / "covered.png");
  const RunResult r = run(dir, "measure covered.png");
  EXPECT_TRUE(r.code == kExitOk || r.code == kExitNoReference) << r.code << " " << r.err;
  if (r.code == kExitOk) {
    // Measured: the board must be flagged as crossing the sheet's edge.
    EXPECT_NE(r.out.find("overhangs"), std::string::npos) << r.out;
  } else {
    expect_one_sentence(r.err);
  }
}

class CliMeasureAbsurdOption : public ::testing::TestWithParam<std::string> {};

TEST_P(CliMeasureAbsurdOption, IsAUsageError) {
  const fs::path dir = temp_dir();
  write_scene(a4_scene(), dir / "good.png");
  const RunResult r = run(dir, "measure good.png " + GetParam());
  EXPECT_EQ(r.code, kExitUsage);
  expect_one_sentence(r.err);
  EXPECT_TRUE(r.out.empty()) << r.out;
}

INSTANTIATE_TEST_SUITE_P(Options, CliMeasureAbsurdOption,
                         ::testing::Values("--units km", "--reference a9", "--min-confidence 2",
                                           "--jobs 0", "--method foo", "--object-height -5",
                                           "--jobs many", "--reference disc:-3", "--no-such-option",
                                           "--reference 5000x7071", "--reference disc:20@middle",
                                           "--box 1,2,3", "--box 10,10,4,100",
                                           "--box 5000,5000,100,100"));

TEST(CliMeasureBadInput, BatchGoesOnAfterABadFile) {
  const fs::path dir = temp_dir();
  write_scene(a4_scene(), dir / "good.png");
  write_bytes(dir / "bad.jpg", "not an image");
  const RunResult r = run(dir, "measure bad.jpg good.png --json all.json");
  EXPECT_EQ(r.code, kExitPartial);
  EXPECT_NE(r.out.find("good.png: a4 found"), std::string::npos) << r.out;
  // One sentence per failed image, then the count.
  ASSERT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 2) << r.err;
  const std::string first = r.err.substr(0, r.err.find('\n') + 1);
  expect_one_sentence(first);
  EXPECT_NE(first.find("bad.jpg"), std::string::npos);
  EXPECT_NE(r.err.find("1 of 2 images failed."), std::string::npos);
  const std::string json = slurp(dir / "all.json");
  EXPECT_NE(json.find("\"results\""), std::string::npos);
  EXPECT_NE(json.find("unreadable_input"), std::string::npos);
}

TEST(CliMeasureBadInput, UnwritableOutput) {
  const fs::path dir = temp_dir();
  write_scene(a4_scene(), dir / "good.png");
  const RunResult r = run(dir, "measure good.png --json no_such_dir/out.json");
  EXPECT_EQ(r.code, kExitOutput);
  expect_one_sentence(r.err);
}

}  // namespace

// The same photos give byte-identical JSON with one job or two, run after run: every random draw
// (GrabCut, k-means) starts from the same state for each photo, whichever thread measures it.
TEST(CliMeasureDeterminism, SameJsonForAnyJobsAndEveryRun) {
  const fs::path dir = temp_dir();
  std::string names;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    synth::RandomSceneOptions options;
    options.width = 1200;
    options.height = 900;
    synth::SceneSpec spec = synth::random_scene(options, seed);
    spec.supersample = 1;
    const std::string name = "scene" + std::to_string(seed) + ".png";
    write_scene(spec, dir / name);
    names += " " + name;
  }
  std::string first;
  for (const char* jobs : {"1", "2", "2", "1"}) {
    const RunResult r = run(dir, "measure" + names + " --jobs " + jobs + " --json out.json");
    ASSERT_TRUE(r.code == kExitOk || r.code == kExitPartial) << r.err;
    const std::string json = slurp(dir / "out.json");
    ASSERT_GT(json.size(), 1000u);
    if (first.empty())
      first = json;
    else
      EXPECT_TRUE(json == first) << "--jobs " << jobs << " gave different JSON";
  }
}
