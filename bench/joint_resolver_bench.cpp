// The joint resolver's cost per file (issue 23: well under a millisecond).
//
//   motionsim_skeleton_bench --benchmark_repetitions=5
//
// BM_ResolveJoints/<rig>: resolve_joints on a loaded clip's skeleton (names,
// then the topology rule over its 16 posed frames, run on every rig to
// check the names): the synthetic human, a Bandai take (Bandai Namco
// Research Motion dataset, CC BY-NC 4.0), its numbered copy (topology
// alone finds the joints) and a BCU take. BM_PairJointsPaper: pair_joints
// with the paper's joints on two clips, as every pair scorer calls it.
// BM_SamplePosedFrames: what a loader adds to sample the posed frames, and
// BM_ResolveJointsRunningTopology: resolve_joints with the topology rule run
// (a loader runs it once and stores its result).
// Rigs whose data folder is absent are not registered.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "motionsim/io/load.h"
#include "motionsim/skeleton/joint_map.h"
#include "motionsim/skeleton/posed_frames.h"
#include "motionsim/synth/synthetic_dataset.h"

namespace {

namespace fs = std::filesystem;
using motionsim::Motion;

fs::path data_dir() { return fs::path(MOTIONSIM_SOURCE_DIR).parent_path() / "shared" / "data"; }

std::string first_bandai_file() {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry :
       fs::recursive_directory_iterator(data_dir() / "bandai-namco" / "dataset-2", ec)) {
    if (entry.path().extension() == ".bvh") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files.empty() ? std::string() : files.front();
}

Motion numbered(const Motion& base) {
  std::vector<motionsim::JointDesc> descs = base.skeleton().descs();
  for (std::size_t j = 0; j < descs.size(); ++j) descs[j].name = "joint_" + std::to_string(j);
  Motion out(std::make_shared<const motionsim::Skeleton>(std::move(descs)), base.fps(),
             base.frame_count(), false);
  for (int f = 0; f < base.frame_count(); ++f) {
    for (int j = 0; j < base.joint_count(); ++j) {
      out.rotation(f, j) = base.rotation(f, j);
      out.translation(f, j) = base.translation(f, j);
    }
  }
  motionsim::attach_posed_frames(out);
  return out;
}

void resolve(benchmark::State& state, std::shared_ptr<const Motion> motion) {
  bool complete = false;
  for (auto _ : state) {
    const motionsim::JointResolution resolution = motionsim::resolve_joints(motion->skeleton());
    complete = resolution.complete();
    benchmark::DoNotOptimize(resolution.joints.data());
  }
  if (!complete) state.SkipWithError("the rig did not resolve");
  state.counters["joints"] = motion->joint_count();
}

void pair_paper(benchmark::State& state, std::shared_ptr<const Motion> motion) {
  for (auto _ : state) {
    const motionsim::JointPairing pairing =
        motionsim::pair_joints(motion->skeleton(), motion->skeleton(), {"paper"});
    benchmark::DoNotOptimize(pairing.a.data());
  }
}

void sample(benchmark::State& state, std::shared_ptr<const Motion> motion) {
  for (auto _ : state) {
    const std::vector<Eigen::Vector3d> positions = motionsim::sample_posed_positions(*motion);
    benchmark::DoNotOptimize(positions.data());
  }
  state.counters["frames"] = motion->frame_count();
}

// resolve_joints on a skeleton carrying posed frames but no stored topology
// result: the topology rule runs every time (what a loader adds once).
void resolve_with_topology(benchmark::State& state, std::shared_ptr<const Motion> motion) {
  const motionsim::Skeleton& loaded = motion->skeleton();
  const motionsim::Skeleton posed = loaded.with_posed_positions(std::vector<Eigen::Vector3d>(
      loaded.posed_positions().begin(), loaded.posed_positions().end()));
  for (auto _ : state) {
    const motionsim::JointResolution resolution = motionsim::resolve_joints(posed);
    benchmark::DoNotOptimize(resolution.joints.data());
  }
}

void register_rig(const std::string& name, std::shared_ptr<const Motion> motion) {
  benchmark::RegisterBenchmark(("BM_ResolveJointsRunningTopology/" + name).c_str(),
                               resolve_with_topology, motion);
  benchmark::RegisterBenchmark(("BM_ResolveJoints/" + name).c_str(), resolve, motion);
  benchmark::RegisterBenchmark(("BM_PairJointsPaper/" + name).c_str(), pair_paper, motion);
  benchmark::RegisterBenchmark(("BM_SamplePosedFrames/" + name).c_str(), sample, motion);
}

}  // namespace

int main(int argc, char** argv) {
  {
    motionsim::SynthOptions options;
    options.frames = 300;
    Motion human = motionsim::generate_synthetic_take(options, 0, 1).motion.clone();
    motionsim::attach_posed_frames(human);
    register_rig("synthetic_human", std::make_shared<const Motion>(std::move(human)));
  }
  const std::string bandai = first_bandai_file();
  if (!bandai.empty()) {
    auto motion = std::make_shared<const Motion>(motionsim::load_motion(bandai));
    register_rig("bandai", motion);
    register_rig("bandai_numbered", std::make_shared<const Motion>(numbered(*motion)));
  }
  const fs::path bcu = data_dir() / "bcu-mocap" / "fbx" / "Walk_01.fbx";
  std::error_code ec;
  if (fs::exists(bcu, ec))
    register_rig("bcu", std::make_shared<const Motion>(motionsim::load_motion(bcu.string())));
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
