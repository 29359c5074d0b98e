// `camruler eval track`: MOT metrics of a tracker output against ground truth (MOT text files),
// or, with --synthetic, the tracking benchmark of docs/TRACKING.md: ByteTrack and BoT-SORT on
// generated sequences (crossing and occluded objects, panning camera) with exact and noisy
// detections.
#include "command.h"
#include "exit_codes.h"

#include "camruler/eval/mot_tally.h"
#include "camruler/eval/track_benchmark_checks.h"
#include "camruler/eval/track_sequence_run.h"
#include "camruler/io/mot_io.h"
#include "camruler/io/mot_tracks.h"
#include "camruler/media/video_writer.h"
#include "camruler/synth/track_sequence.h"
#include "camruler/track/mot_metrics.h"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

namespace camruler::app {
namespace {

struct EvalTrackArgs {
  std::string gt, pred;
  double iou = 0.5;
  bool synthetic = false;
  int sequences = 5;
  int frames = 300;
  uint64_t seed = 1;
  std::string write_dir;
  bool write_video = false;
};

void print_report(const std::string& label, const track::MotReport& r) {
  std::printf(
      "%-26s MOTA %6.3f  IDF1 %6.3f  HOTA %5.3f  IDSW %4d  Frag %4d  MT %3d  PT %3d  ML %3d"
      "  FP %5d  FN %5d  Prec %5.3f  Rec %5.3f  MOTP %5.3f\n",
      label.c_str(), r.mota, r.idf1, r.hota, r.id_switches, r.fragmentations, r.mostly_tracked,
      r.partially_tracked, r.mostly_lost, r.false_positives, r.false_negatives, r.precision,
      r.recall, r.motp);
}

int run_files(const EvalTrackArgs& a) {
  auto gt = io::read_mot_file(a.gt);
  if (auto* e = std::get_if<io::MotReadError>(&gt)) {
    std::cerr << "camruler: " << e->message << "\n";
    return kExitInput;
  }
  auto pred = io::read_mot_file(a.pred);
  if (auto* e = std::get_if<io::MotReadError>(&pred)) {
    std::cerr << "camruler: " << e->message << "\n";
    return kExitInput;
  }
  track::MotOptions options;
  options.iou_threshold = a.iou;
  const track::MotReport r = track::evaluate_mot(io::mot_boxes(std::get<0>(gt), true),
                                                 io::mot_boxes(std::get<0>(pred), false), options);
  std::printf("frames %d  ground-truth boxes %d (%d ids)  predicted boxes %d (%d ids)\n", r.frames,
              r.ground_truth_boxes, r.ground_truth_ids, r.predicted_boxes, r.predicted_ids);
  print_report("result", r);
  std::printf(
      "IDP %.3f  IDR %.3f  IDTP %d  IDFP %d  IDFN %d  TP %d  DetA %.3f  AssA %.3f  "
      "LocA %.3f\n",
      r.idp, r.idr, r.idtp, r.idfp, r.idfn, r.true_positives, r.deta, r.assa, r.loca);
  return kExitOk;
}

int run_synthetic(const EvalTrackArgs& a) {
  if (!a.write_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(a.write_dir, ec);
    if (ec) {
      std::cerr << "camruler: cannot create " << a.write_dir << ": " << ec.message() << ".\n";
      return kExitOutput;
    }
  }
  const track::TrackerConfig configs[2] = {track::TrackerConfig::bytetrack(),
                                           track::TrackerConfig::botsort()};
  const synth::DetectionNoise noises[2] = {synth::DetectionNoise::exact(),
                                           synth::DetectionNoise::noisy()};
  const char* noise_names[2] = {"exact", "noisy"};
  eval::MotTally totals[2][2];  // [noise][tracker]
  double update_ms[2][2] = {}, render_ms = 0;
  std::printf(
      "Generated sequences: %d x %d frames, 640x480, seed %llu (crossing objects, "
      "pillars, panning + shaking camera)\n",
      a.sequences, a.frames, static_cast<unsigned long long>(a.seed));
  for (int s = 0; s < a.sequences; ++s) {
    synth::TrackSequenceOptions options;
    options.frames = a.frames;
    const uint64_t seed = a.seed * 1000 + uint64_t(s);
    const synth::TrackSequence seq = synth::make_track_sequence(options, seed);
    const std::string prefix = a.write_dir + "/seq" + std::to_string(s + 1) + "_";
    if (!a.write_dir.empty()) {
      if (auto e = io::write_mot_file(prefix + "gt.txt",
                                      io::mot_records(eval::sequence_truth(seq), 1))) {
        std::cerr << "camruler: " << *e << "\n";
        return kExitOutput;
      }
    }
    if (!a.write_dir.empty() && a.write_video) {
      // MJPG at high quality: lossy, but close enough for camera-motion compensation.
      media::VideoWriter writer(prefix + "video.avi",
                                media::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30,
                                cv::Size(options.width, options.height));
      if (!writer.isOpened()) {
        std::cerr << "camruler: cannot write " << prefix << "video.avi.\n";
        return kExitOutput;
      }
      writer.set(cv::VIDEOWRITER_PROP_QUALITY, 95);
      for (int f = 0; f < seq.frame_count(); ++f) writer.write(synth::render_track_frame(seq, f));
    }
    for (int n = 0; n < 2; ++n) {
      const auto dets = synth::sequence_detections(seq, noises[n], seed + 77);
      if (!a.write_dir.empty()) {
        if (auto e = io::write_mot_file(prefix + "det_" + noise_names[n] + ".txt",
                                        io::detection_records(dets))) {
          std::cerr << "camruler: " << *e << "\n";
          return kExitOutput;
        }
      }
      for (int t = 0; t < 2; ++t) {
        const bool frames = configs[t].tracker_type == track::TrackerType::kBotSort;
        const eval::SequenceRun run = eval::run_on_sequence(seq, dets, configs[t], frames);
        totals[n][t].add(run.report);
        update_ms[n][t] += run.update_ms_per_frame / a.sequences;
        if (frames) render_ms += run.render_ms_per_frame / (2 * a.sequences);
        std::printf("  seq %d %-5s %-9s MOTA %6.3f  IDF1 %6.3f  HOTA %5.3f  IDSW %3d\n", s + 1,
                    noise_names[n], track::tracker_type_name(configs[t].tracker_type),
                    run.report.mota, run.report.idf1, run.report.hota, run.report.id_switches);
      }
    }
  }
  std::printf("\nAll sequences:\n");
  eval::TrackBenchmarkReports overall;
  for (int n = 0; n < 2; ++n)
    for (int t = 0; t < 2; ++t) {
      overall[n][t] = totals[n][t].total();
      print_report(std::string(track::tracker_type_name(configs[t].tracker_type)) + " / " +
                       noise_names[n] + " detections",
                   overall[n][t]);
    }
  std::printf(
      "\nmean tracker update (ms/frame, incl. camera-motion compensation for botsort): "
      "bytetrack %.3f / %.3f, botsort %.3f / %.3f (exact / noisy); frame rendering "
      "%.3f\n",
      update_ms[0][0], update_ms[1][0], update_ms[0][1], update_ms[1][1], render_ms);
  std::printf("\nDone-when checks:\n");
  bool all_pass = true;
  for (const eval::BenchmarkCheck& c : eval::track_benchmark_checks(overall)) {
    std::printf("  [%s] %s\n", c.pass ? "pass" : "FAIL", c.what.c_str());
    all_pass = all_pass && c.pass;
  }
  return all_pass ? kExitOk : kExitPartial;
}

RunFn setup_eval_track(CLI::App& sub) {
  auto a = std::make_shared<EvalTrackArgs>();
  sub.add_option("--gt", a->gt, "Ground truth, MOT text (frame,id,x,y,w,h,flag,...)");
  sub.add_option("--pred", a->pred, "Tracker output, MOT text (frame,id,x,y,w,h,score,...)");
  sub.add_option("--iou", a->iou, "IoU at which a prediction matches a ground-truth box")
      ->check(CLI::Range(0.01, 1.0));
  sub.add_flag("--synthetic", a->synthetic,
               "Run ByteTrack and BoT-SORT on generated sequences with exact and noisy "
               "detections and print the figures of docs/TRACKING.md");
  sub.add_option("--sequences", a->sequences, "Generated sequences (--synthetic)")
      ->check(CLI::Range(1, 1000));
  sub.add_option("--frames", a->frames, "Frames per generated sequence (--synthetic)")
      ->check(CLI::Range(2, 100000));
  sub.add_option("--seed", a->seed, "Seed of the generated sequences (--synthetic)");
  sub.add_option("--write", a->write_dir,
                 "Also write each sequence's gt.txt, det_exact.txt, det_noisy.txt here");
  sub.add_flag("--write-video", a->write_video,
               "With --write: also write each sequence's frames as seqN_video.avi (MJPG)");
  return [a] {
    if (a->synthetic) {
      if (!a->gt.empty() || !a->pred.empty()) {
        std::cerr << "camruler: --synthetic generates its own ground truth; drop --gt/--pred.\n";
        return int(kExitUsage);
      }
      return run_synthetic(*a);
    }
    if (a->gt.empty() || a->pred.empty()) {
      std::cerr << "camruler: eval track needs --gt and --pred (or --synthetic).\n";
      return int(kExitUsage);
    }
    return run_files(*a);
  };
}

const bool registered = register_command(
    {"eval track", "MOT metrics (MOTA, IDF1, ID switches, MT/ML) of a tracker output",
     &setup_eval_track});

}  // namespace
}  // namespace camruler::app
