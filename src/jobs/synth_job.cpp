#include "motionsim/jobs/synth_job.h"

#include <nlohmann/json.hpp>
#include <sstream>

#include "motionsim/core/error.h"
#include "motionsim/core/thread_limit.h"
#include "motionsim/jobs/number_text.h"

namespace motionsim {
namespace {

SynthOptions takes_options(const SynthRequest& request) {
  SynthOptions synth = request.synth;
  if (request.takes) synth.takes = *request.takes;
  // Every take exactly `frames` long: the length factor is still drawn (so
  // everything else about a take is as without it) but is 1.
  if (request.exact_length) synth.variation.length_jitter = 0.0;
  return synth;
}

SynthSequenceOptions sequence_options(const SynthRequest& request) {
  SynthSequenceOptions sequence;
  sequence.takes = request.synth;
  sequence.frames = request.sequence_frames.value_or(sequence.frames);
  sequence.transition_s = request.transition_s.value_or(sequence.transition_s);
  return sequence;
}

}  // namespace

std::vector<RequestProblem> SynthRequest::validate() const {
  std::vector<RequestProblem> problems;
  if (out_dir.empty()) problems.push_back({"out_dir", "no output folder given"});
  if (sequence_frames) {
    if (takes) {
      problems.push_back(
          {"takes", "takes does not apply to sequences (a sequence draws its own performances)"});
    }
    if (exact_length) {
      problems.push_back(
          {"exact_length", "exact_length does not apply to sequences (set sequence_frames)"});
    }
    try {
      validate_synth_sequence_options(sequence_options(*this));
    } catch (const Error& e) {
      problems.push_back({e.field().empty() ? "sequence_frames" : e.field(), e.message()});
    }
    if (sequences && (*sequences < 1 || *sequences > kMaxSyntheticSequences)) {
      problems.push_back({"sequences", "sequences must be 1.." +
                                           std::to_string(kMaxSyntheticSequences) + ", got " +
                                           std::to_string(*sequences)});
    }
  } else {
    if (sequences) problems.push_back({"sequences", "sequences needs sequence_frames"});
    if (transition_s) problems.push_back({"transition_s", "transition_s needs sequence_frames"});
    try {
      validate_synth_options(takes_options(*this));
    } catch (const Error& e) {
      problems.push_back({e.field().empty() ? "synth" : e.field(), e.message()});
    }
  }
  check_threads(threads, problems);
  return problems;
}

SynthReport run_synth(const SynthRequest& request) {
  throw_if_invalid(request.validate());
  const ThreadLimit limit(request.threads);
  SynthReport report;
  if (request.sequence_frames) {
    report.sequence = sequence_options(request);
    report.synth = report.sequence.takes;
    report.sequences =
        write_synthetic_sequences(report.sequence, request.sequences.value_or(1), request.out_dir);
  } else {
    report.synth = takes_options(request);
    report.takes = write_synthetic_dataset(report.synth, request.out_dir);
  }
  return report;
}

std::string synth_report_json(const SynthReport& report, int indent) {
  const SynthOptions& synth = report.synth;
  if (report.takes) {
    nlohmann::json takes = nlohmann::json::array();
    for (const SynthWrittenTake& take : report.takes->takes) {
      takes.push_back({{"movement", take.movement_name},
                       {"take", take.take},
                       {"bvh", take.bvh_path},
                       {"warp", take.warp_path},
                       {"frames", take.frame_count}});
    }
    const nlohmann::json out = {{"out_dir", report.takes->out_dir},
                                {"manifest", report.takes->manifest_path},
                                {"movements", synth.movements},
                                {"takes_per_movement", synth.takes},
                                {"fps", synth.fps},
                                {"seed", synth.seed},
                                {"takes", takes}};
    return out.dump(indent);
  }
  nlohmann::json sequences = nlohmann::json::array();
  for (const SynthWrittenSequence& s : report.sequences->sequences) {
    sequences.push_back({{"sequence", s.index},
                         {"bvh", s.bvh_path},
                         {"segments", s.segments_path},
                         {"frames", s.frame_count},
                         {"segment_count", s.segment_count}});
  }
  const nlohmann::json out = {{"out_dir", report.sequences->out_dir},
                              {"manifest", report.sequences->manifest_path},
                              {"movements", synth.movements},
                              {"fps", synth.fps},
                              {"seed", synth.seed},
                              {"sequence_frames", report.sequence.frames},
                              {"transition_s", report.sequence.transition_s},
                              {"sequences", sequences}};
  return out.dump(indent);
}

std::string synth_report_text(const SynthReport& report) {
  const SynthOptions& synth = report.synth;
  std::ostringstream out;
  if (report.takes) {
    const SynthDatasetSummary& summary = *report.takes;
    out << "wrote " << summary.takes.size() << " takes (" << synth.movements << " movements x "
        << synth.takes << ") at " << format_number(synth.fps) << " fps, seed " << synth.seed
        << ", to " << summary.out_dir << '\n';
    for (const SynthWrittenTake& take : summary.takes) {
      out << "  " << take.bvh_path << "  " << take.frame_count << " frames  (+ " << take.warp_path
          << ")\n";
    }
    out << "  " << summary.manifest_path << '\n';
    return out.str();
  }
  const SynthSequenceSummary& summary = *report.sequences;
  const SynthSequenceOptions& sequence = report.sequence;
  out << "wrote " << summary.sequences.size() << " sequence"
      << (summary.sequences.size() == 1 ? "" : "s") << " of " << sequence.frames << " frames ("
      << sequence.takes.movements << " movements, " << format_number(sequence.transition_s)
      << " s transitions) at " << format_number(sequence.takes.fps) << " fps, seed "
      << sequence.takes.seed << ", to " << summary.out_dir << '\n';
  for (const SynthWrittenSequence& s : summary.sequences) {
    out << "  " << s.bvh_path << "  " << s.frame_count << " frames, " << s.segment_count
        << " movements  (+ " << s.segments_path << ")\n";
  }
  out << "  " << summary.manifest_path << '\n';
  return out.str();
}

}  // namespace motionsim
