#include "daemon/runtime/recorder.hpp"

#include <filesystem>

#include "config/orientd_config.hpp"
#include "io/csv.hpp"

namespace orientd {

Recorder::~Recorder() { (void)close(); }

Status Recorder::open(const EstimatorConfig& estimator_cfg) {
  if (!opt_.output_csv.empty()) {
    output_csv_ = std::fopen(opt_.output_csv.c_str(), "w");
    if (!output_csv_) return Status::failure("cannot write " + opt_.output_csv);
    io::write_output_header(output_csv_);
  }
  if (opt_.record_dir.empty()) return {};
  std::error_code ec;
  std::filesystem::create_directories(opt_.record_dir, ec);
  if (ec) return Status::failure("cannot create " + opt_.record_dir + ": " + ec.message());
  const std::string d = opt_.record_dir + "/";
  OrientdConfig effective = opt_.config;
  effective.estimator = estimator_cfg;
  if (std::FILE* c = std::fopen((d + "config.toml").c_str(), "w")) {
    std::fputs("# Effective configuration of a live orientd run (estimator as it ran). Replay with:\n"
               "#   orientd replay --config config.toml --gyro gyro.csv --trackers trackers.csv --out replay.csv\n",
               c);
    std::fputs(to_toml(effective).c_str(), c);
    std::fclose(c);
  } else {
    return Status::failure("cannot write " + d + "config.toml");
  }
  rec_output_ = std::fopen((d + "output.csv").c_str(), "w");
  rec_gyro_ = std::fopen((d + "gyro.csv").c_str(), "w");
  rec_trackers_ = std::fopen((d + "trackers.csv").c_str(), "w");
  if (!rec_output_ || !rec_gyro_ || !rec_trackers_) return Status::failure("cannot write the recording in " + opt_.record_dir);
  io::write_output_header(rec_output_);
  io::write_gyro_header(rec_gyro_);
  io::write_trackers_header(rec_trackers_);
  return {};
}

void Recorder::write_truth(const SimWorld& world, Timestamp t0) {
  if (opt_.record_dir.empty()) return;
  if (std::FILE* f = std::fopen((opt_.record_dir + "/truth.csv").c_str(), "w")) {
    io::write_truth_header(f);
    const Timestamp end = t0 + opt_.config.run.duration;
    for (const auto& t : world.data.truth)
      if (t.t <= end) io::write_truth_row(f, t);
    std::fclose(f);
  }
}

void Recorder::on_output(const OutputWire& w, const EstimatorOutput& o) {
  sent_by_counter_[w.counter] = w.sent_ns;
  if (output_csv_) io::write_output_row(output_csv_, o);
  if (rec_output_) io::write_output_row(rec_output_, o);
}

void Recorder::drain() {
  io::CanFrame f;
  char text[io::kMaxCanText];
  while (frames_.try_pop(f)) {
    if (!opt_.print_frames) continue;
    const std::size_t n = io::format_can_text(f, text, sizeof text);
    const double t_s = static_cast<double>(sent_by_counter_[f.data[0]]) * 1e-9;
    std::printf("(%.6f) out %.*s\n", t_s, static_cast<int>(n), text);
  }
  GyroSample g;
  while (gyro_.try_pop(g))
    if (rec_gyro_) io::write_gyro_row(rec_gyro_, g, true);
  TrackerWire t;
  while (trackers_.try_pop(t))
    if (rec_trackers_) io::write_trackers_row(rec_trackers_, from_wire(t), true);
}

bool Recorder::close() {
  bool ok = true;
  for (std::FILE** f : {&output_csv_, &rec_output_, &rec_gyro_, &rec_trackers_}) {
    if (*f && std::fclose(*f) != 0) ok = false;
    *f = nullptr;
  }
  return ok;
}

}  // namespace orientd
