// Writing the synthetic data set: BVH takes, ground-truth warp files and a
// manifest. JSON goes through nlohmann::ordered_json, whose number output is
// its own shortest round-trip formatting (no locale, no printf), so the
// files are byte-identical for identical takes.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "motionsim/core/atomic_file.h"
#include "motionsim/core/error.h"
#include "motionsim/io/bvh.h"
#include "motionsim/synth/synthetic_dataset.h"

namespace motionsim {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr int kFormatVersion = 1;

Json vector_json(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

Json variation_json(const SynthVariation& v) {
  return Json{{"length_jitter", v.length_jitter},
              {"time_warp", v.time_warp},
              {"offset_deg", v.offset_deg},
              {"root_offset_cm", v.root_offset_cm},
              {"amplitude_jitter", v.amplitude_jitter},
              {"gamma_max", v.gamma_max},
              {"noise_min_deg", v.noise_min_deg},
              {"noise_max_deg", v.noise_max_deg},
              {"drift_deg", v.drift_deg}};
}

Json options_json(const SynthOptions& o) {
  return Json{{"movements", o.movements}, {"takes", o.takes},
              {"frames", o.frames},       {"fps", o.fps},
              {"seed", o.seed},           {"variation", variation_json(o.variation)}};
}

Json warp_json(const SynthTake& take, const SynthOptions& options) {
  const SynthTakeParameters& p = take.parameters;
  const Skeleton& skeleton = take.motion.skeleton();
  Json offsets = Json::object();
  for (int j = 0; j < skeleton.joint_count(); ++j)
    offsets[skeleton.name(j)] = vector_json(p.joint_offsets[j].xyz_deg);

  const double canonical_last = options.frames - 1;
  Json canonical_time = Json::array(), canonical_frame = Json::array(),
       canonical_seconds = Json::array();
  for (const double u : take.canonical_time_of_frame) {
    canonical_time.push_back(u);
    canonical_frame.push_back(u * canonical_last);
    canonical_seconds.push_back(u * canonical_last / options.fps);
  }
  return Json{
      {"format", "motionsim-synth-warp"},
      {"version", kFormatVersion},
      {"movement", take.movement_name},
      {"take", take.take},
      {"bvh", take.file_stem() + ".bvh"},
      {"fps", take.motion.fps()},
      {"frame_count", take.motion.frame_count()},
      {"canonical_frame_count", options.frames},
      {"seed", options.seed},
      {"parameters",
       {{"take_seed", p.take_seed},
        {"length_factor", p.length_factor},
        {"time_warp",
         {{"formula", "u = s + sum_k a_k sin(k pi s) / (k pi), s = frame / (frame_count - 1)"},
          {"coefficients", p.time_warp_coefficients}}},
        {"amplitude_scale", p.amplitude},
        {"gamma", p.gamma},
        {"gamma_applies_to", "each joint-axis angle curve normalised to its canonical range"},
        {"noise_deg", p.noise_deg},
        {"noise",
         "white Gaussian per frame and channel, standard deviation noise_deg (root: 0.5 cm per "
         "degree)"},
        {"drift_deg", p.drift_deg},
        {"drift",
         "per channel sum_k b_k sin(k pi u + phi_k), k = 1..4, b_k ~ N(0, drift_deg^2 / 2), u "
         "canonical time"},
        {"root_offset_cm", vector_json(p.root_offset_cm)},
        {"joint_offsets_deg", offsets}}},
      // Per take frame: its time in the movement's canonical timing.
      {"canonical_time", canonical_time},
      {"canonical_frame", canonical_frame},
      {"canonical_seconds", canonical_seconds},
  };
}

}  // namespace

SynthDatasetSummary write_synthetic_dataset(const SynthOptions& options,
                                            const std::string& out_dir) {
  if (out_dir.empty()) throw_invalid_argument("no output folder given");
  const SynthTakeGenerator generator(options);  // validates the options
  ensure_output_folder(out_dir, "cannot write output: not a folder", "output folder");
  const fs::path dir(out_dir);
  SynthDatasetSummary summary;
  summary.out_dir = out_dir;
  Json movements = Json::array();
  for (int m = 0; m < options.movements; ++m) movements.push_back(synthetic_movement_name(m));
  // Takes are made and written in parallel, one at a time per thread (so
  // memory stays flat for large requests), and listed in movement-major
  // order whatever the threads did: the files do not depend on them.
  const int count = options.movements * options.takes;
  std::vector<SynthWrittenTake> written(static_cast<std::size_t>(count));
  std::vector<Json> manifest_entries(static_cast<std::size_t>(count));
  tbb::parallel_for(
      tbb::blocked_range<int>(0, count, 1), [&](const tbb::blocked_range<int>& range) {
        for (int index = range.begin(); index != range.end(); ++index) {
          const SynthTake take = generator.take(index / options.takes, index % options.takes + 1);
          SynthWrittenTake& out = written[index];
          out.movement_name = take.movement_name;
          out.take = take.take;
          out.bvh_path = (dir / (take.file_stem() + ".bvh")).string();
          out.warp_path = (dir / (take.file_stem() + ".warp.json")).string();
          out.frame_count = take.motion.frame_count();
          write_bvh_file(take.motion, out.bvh_path);
          write_file_atomic(out.warp_path, warp_json(take, options).dump(1) + "\n");
          manifest_entries[index] = Json{
              {"movement", take.movement_name},           {"take", take.take},
              {"bvh", take.file_stem() + ".bvh"},         {"warp", take.file_stem() + ".warp.json"},
              {"frame_count", take.motion.frame_count()}, {"fps", take.motion.fps()}};
        }
      });
  Json manifest_takes = Json::array();
  for (Json& entry : manifest_entries) manifest_takes.push_back(std::move(entry));
  summary.takes = std::move(written);
  const Json manifest{{"format", "motionsim-synth-manifest"},
                      {"version", kFormatVersion},
                      {"generator", "motionsim synth"},
                      {"skeleton", "motionsim human (21 joints, Vicon/CMU names, cm, Y up, ZXY)"},
                      {"options", options_json(options)},
                      {"movements", movements},
                      {"takes", manifest_takes}};
  summary.manifest_path = (dir / "manifest.json").string();
  write_file_atomic(summary.manifest_path, manifest.dump(2) + "\n");
  return summary;
}

}  // namespace motionsim
