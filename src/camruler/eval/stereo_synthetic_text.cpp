#include "camruler/eval/stereo_synthetic_text.h"

#include "camruler/eval/stereo_statistics.h"

#include <array>
#include <cmath>
#include <map>

namespace camruler::eval {

namespace {

constexpr const char* kModelNames[] = {"pinhole", "linear", "mlp"};

}  // namespace

std::string synthetic_stereo_text(const SyntheticStereoReport& r) {
  if (!r.ok) return "failed: " + r.reason + "\n";
  std::string text = "mlp training loss (MSE on standardised log outputs) " +
                     fixed_decimals(r.mlp.final_loss, 5) + " after " +
                     std::to_string(r.mlp.loss_per_epoch.size()) + " epochs\n";
  text += "distance_cm  objects  distance error % (pinhole  linear  mlp)\n";
  std::map<int, std::vector<const SyntheticObjectResult*>> by_distance;
  for (const auto& obj : r.objects)
    by_distance[int(std::lround(obj.distance_mm / 10))].push_back(&obj);
  std::array<std::array<std::vector<double>, 3>, 3> acc;  // model, quantity
  int unmatched = 0;
  for (const auto& [cm, objs] : by_distance) {
    std::array<std::vector<double>, 3> err;
    for (const auto* obj : objs) {
      if (!obj->matched) {
        ++unmatched;
        continue;
      }
      for (size_t m = 0; m < 3; ++m) {
        const auto& e = obj->estimates[m];
        if (!e) continue;
        err[m].push_back(100 - stereo::accuracy_percent(e->distance_mm, obj->distance_mm));
        acc[m][0].push_back(stereo::accuracy_percent(e->distance_mm, obj->distance_mm));
        acc[m][1].push_back(stereo::accuracy_percent(e->width_mm, obj->width_mm));
        acc[m][2].push_back(stereo::accuracy_percent(e->height_mm, obj->height_mm));
      }
    }
    text += "  " + std::to_string(cm) + (cm < 100 ? "         " : "        ") +
            std::to_string(objs.size()) + "        " + fixed_decimals(mean_of(err[0]), 2) + "    " +
            fixed_decimals(mean_of(err[1]), 2) + "    " + fixed_decimals(mean_of(err[2]), 2) + "\n";
  }
  text += "model     mean accuracy: distance  width   height\n";
  for (size_t m = 0; m < 3; ++m) {
    const std::string name = kModelNames[m];
    text += name + std::string(10 - name.size(), ' ') + "               " +
            fixed_decimals(mean_of(acc[m][0]), 2) + "%   " + fixed_decimals(mean_of(acc[m][1]), 2) +
            "%  " + fixed_decimals(mean_of(acc[m][2]), 2) + "%\n";
  }
  text += "unmatched objects: " + std::to_string(unmatched) + "\n";
  return text;
}

std::string synthetic_stereo_tables(uint64_t seed, stereo::MatchMethod method, int* failed) {
  std::string text =
      std::string(
          "Generated stereo scenes: 640x480, f = 550 px, baseline 75 mm, reference object "
          "200 x 150 mm at 50, 65, ..., 200 cm; test objects 120x90, 160x110, 90x140 mm "
          "across the image at 50, 60, ..., 200 cm; exact boxes, NCC method ") +
      stereo::match_method_name(method) + "\n";
  for (bool calibrated : {true, false}) {
    SyntheticStereoOptions options;
    options.calibrated = calibrated;
    options.seed = seed;
    options.match.method = method;
    const SyntheticStereoReport r = evaluate_synthetic_stereo(options);
    text += std::string("\n") +
            (calibrated ? "calibrated (rectified with the rig's calibration)"
                        : "uncalibrated (raw frames: right camera turned ~0.4 deg, "
                          "k1 = -0.06; pinhole with the nominal f and B)") +
            "\n" + synthetic_stereo_text(r);
    *failed += !r.ok;
  }
  return text;
}

}  // namespace camruler::eval
