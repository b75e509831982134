#pragma once
// The synth job (`motionsim synth --out DIR`, Python's synth): the
// request and its checks, the run (the synthetic takes, or long sequences
// of movements in a row), and the report's JSON document and text. The data
// set itself: motionsim/synth/.

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "motionsim/jobs/request.h"
#include "motionsim/synth/synthetic_dataset.h"
#include "motionsim/synth/synthetic_sequence.h"

namespace motionsim {

struct SynthRequest {
  std::string out_dir;
  // movements, frames, fps, seed and variation of the performances
  // (SynthOptions' defaults); `takes` per movement with takes mode only.
  SynthOptions synth;
  std::optional<int> takes;            // default synth.takes; not with sequence_frames
  bool exact_length = false;           // every take exactly `frames` long (takes mode)
  std::optional<int> sequence_frames;  // long sequences of this many frames instead of takes
  std::optional<int> sequences;        // with sequence_frames: how many (default 1)
  std::optional<double> transition_s;  // with sequence_frames: seconds between movements
  int threads = 0;                     // 0: all cores; the files do not depend on it

  std::vector<RequestProblem> validate() const;
};

// What was written: takes, or sequences.
struct SynthReport {
  SynthOptions synth;             // as used
  SynthSequenceOptions sequence;  // sequences mode
  std::optional<SynthDatasetSummary> takes;
  std::optional<SynthSequenceSummary> sequences;
};

// Throws Error(kInvalidArgument) listing the request's problems, else writes.
SynthReport run_synth(const SynthRequest& request);

// `motionsim synth --json`'s document, indented by `indent` spaces.
std::string synth_report_json(const SynthReport& report, int indent = 2);
// `motionsim synth`'s text.
std::string synth_report_text(const SynthReport& report);

}  // namespace motionsim
