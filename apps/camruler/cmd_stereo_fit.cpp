// `camruler stereo fit`: fits the linear or mlp distance-and-size model (stereo/distance_model.h)
// on the reference CSV of `stereo collect` (io/stereo_reference_csv.h) and writes the model file.
#include "command.h"
#include "exit_codes.h"
#include "stereo_common.h"

#include "camruler/io/stereo_model_io.h"
#include "camruler/io/stereo_reference_csv.h"
#include "camruler/stereo/distance_model.h"

#include <iostream>

namespace camruler::app {
namespace {

struct FitCliOptions {
  std::string data, output, type = "mlp";
  int epochs = 1000, batch = 1;
  double lr = 1e-3;
  uint64_t seed = 7;
};

RunFn setup_stereo_fit(CLI::App& sub) {
  auto o = std::make_shared<FitCliOptions>();
  sub.add_option("data", o->data, "reference CSV written by stereo collect")->required();
  sub.add_option("-o,--output", o->output, "model file to write (YAML)")->required();
  sub.add_option("--type", o->type, "mlp (the paper's network) or linear")->capture_default_str();
  sub.add_option("--epochs", o->epochs, "mlp epochs")->capture_default_str();
  sub.add_option("--lr", o->lr, "mlp Adam learning rate")->capture_default_str();
  sub.add_option("--batch", o->batch, "mlp samples per Adam step")->capture_default_str();
  sub.add_option("--seed", o->seed, "mlp initial weights")->capture_default_str();
  return [o]() -> int {
    const char* me = "camruler stereo fit: ";
    const auto kind = stereo::parse_model_kind(o->type);
    if (!kind || *kind == stereo::ModelKind::kPinhole) {
      std::cerr << me << "--type is mlp or linear (pinhole comes from the calibration).\n";
      return kExitUsage;
    }
    if (o->epochs < 1 || !(o->lr > 0) || o->batch < 1) {
      std::cerr << me << "--epochs, --lr and --batch must be positive.\n";
      return kExitUsage;
    }
    auto read = io::read_reference_csv(o->data);
    if (auto* error = std::get_if<std::string>(&read)) {
      std::cerr << me << *error << "\n";
      return kExitInput;
    }
    const auto& samples = std::get<std::vector<stereo::ReferenceSample>>(read);
    stereo::FitOptions options;
    options.mlp.epochs = o->epochs;
    options.mlp.learning_rate = o->lr;
    options.mlp.batch_size = o->batch;
    options.seed = o->seed;
    const stereo::FitReport report = stereo::fit_model(*kind, samples, options);
    if (!report.ok) {
      std::cerr << me << report.reason << ".\n";
      return kExitInput;
    }
    std::cout << stereo::model_kind_name(*kind) << " fitted on " << samples.size()
              << " reference samples\n";
    if (*kind == stereo::ModelKind::kMlp) {
      std::cout << "training loss (MSE on standardised " << (report.model.log_space ? "log " : "")
                << "outputs): first epoch " << fixed(report.loss_per_epoch.front(), 5) << ", last "
                << fixed(report.final_loss, 6) << "\n";
    }
    std::cout << "distance_mm  distance_err_mm  width_err_mm  height_err_mm\n";
    for (const auto& r : report.residuals)
      std::cout << fixed(r.distance_mm, 1) << "       " << fixed(r.distance_error_mm, 2)
                << "          " << fixed(r.width_error_mm, 2) << "          "
                << fixed(r.height_error_mm, 2) << "\n";
    const std::string write_error = io::write_distance_model(o->output, report.model);
    if (!write_error.empty()) {
      std::cerr << me << write_error << "\n";
      return kExitOutput;
    }
    return kExitOk;
  };
}

const bool registered_fit =
    register_command({"stereo fit", "Fit the linear or mlp distance model on stereo collect's CSV",
                      &setup_stereo_fit});

}  // namespace
}  // namespace camruler::app
