#include "motionsim/report/viewer_pages.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>

#include "motionsim/core/atomic_file.h"
#include "motionsim/core/error.h"
#include "motionsim/io/load.h"
#include "motionsim/report/table1.h"
#include "motionsim/view/html_text.h"
#include "motionsim/view/viewer_data.h"
#include "motionsim/view/viewer_page.h"
#include "report/number_format.h"

namespace motionsim {

namespace {

Comparison comparison_of(PairSet set) {
  return set == PairSet::kAligned || set == PairSet::kNonAligned ? Comparison::kAlignment
                                                                 : Comparison::kSimilarity;
}

// Metric indices (into result.metrics) by Table 1 merit for a comparison:
// lowest overlap, then highest MAP, then Table 1 order. NaN last.
std::vector<std::size_t> metrics_by_merit(const EvaluationResult& result, Comparison comparison) {
  std::vector<std::size_t> order(result.metrics.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  auto key = [&](std::size_t k) {
    const ComparisonResult& r = result.metrics[k].of(comparison);
    const double overlap = std::isfinite(r.overlap.value) ? r.overlap.value : INFINITY;
    const double map = std::isfinite(r.map.value) ? r.map.value : -INFINITY;
    return std::make_pair(overlap, -map);
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t x, std::size_t y) { return key(x) < key(y); });
  return order;
}

// Similarity oriented so that higher is more similar.
double similarity(const Metric& metric, double score) {
  return metric.higher_is_more_similar() ? score : -score;
}

// Rank fraction of each value among `values`: 0 for the least, 1 for the
// most similar; ties share their mean rank. NaN values rank lowest.
std::vector<double> rank_fractions(const std::vector<double>& values) {
  const std::size_t n = values.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  auto value = [&](std::size_t i) { return std::isfinite(values[i]) ? values[i] : -INFINITY; };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t x, std::size_t y) { return value(x) < value(y); });
  std::vector<double> out(n, 0.0);
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j + 1 < n && value(order[j + 1]) == value(order[i])) ++j;
    const double rank = (static_cast<double>(i) + static_cast<double>(j)) / 2.0;
    for (std::size_t t = i; t <= j; ++t)
      out[order[t]] = n > 1 ? rank / static_cast<double>(n - 1) : 0.0;
    i = j + 1;
  }
  return out;
}

std::string file_name(PairSet set, const std::string& kind) {
  return "viewers/" + std::string(pair_set_name(set)) + "-" + kind + ".html";
}

// The clips of the evaluation, rebuilt on demand: takes loaded once, aligned
// clips by the same DTW as evaluate_takes.
class ClipCache {
 public:
  ClipCache(const EvaluationResult& result, const EvaluationOptions& options)
      : result_(result), options_(options) {}

  const Motion& clip(const ClipRef& ref) {
    const TakeTriplet& triplet = result_.triplets[ref.triplet];
    if (is_take_clip(ref.clip)) return take(triplet.takes[ref.clip - kAlignedPerTriplet]);
    const int key = ref.triplet * kClipsPerTriplet + ref.clip;
    auto found = aligned_.find(key);
    if (found != aligned_.end()) return *found->second;
    const AlignedClipSpec spec = aligned_clip_spec(ref.clip);
    const Motion& input = take(triplet.takes[spec.input_take]);
    const Motion& target = take(triplet.takes[spec.target_take]);
    const JointPairing joints =
        pair_joints(input.skeleton(), target.skeleton(), options_.joints, options_.joint_overrides);
    const DtwResult warp = dynamic_time_warp(input, target, joints, options_.dtw);
    return *aligned_
                .emplace(key, std::make_unique<Motion>(apply_time_warp(input, warp, target.fps())))
                .first->second;
  }

 private:
  const Motion& take(int key) {
    auto found = takes_.find(key);
    if (found != takes_.end()) return *found->second;
    const std::string& path = result_.take_paths[key];
    // The evaluation's take (AnimationStack), not each file's first.
    return *takes_
                .emplace(key,
                         std::make_unique<Motion>(load_motion(path, LoadOptions{options_.take})))
                .first->second;
  }

  const EvaluationResult& result_;
  const EvaluationOptions& options_;
  std::map<int, std::unique_ptr<Motion>> takes_;
  std::map<int, std::unique_ptr<Motion>> aligned_;
};

}  // namespace

std::vector<ViewerPageLink> choose_viewer_pairs(const EvaluationResult& result) {
  std::vector<ViewerPageLink> links;
  if (result.metrics.empty()) return links;
  for (PairSet set : kAllPairSets) {
    const std::vector<int>& members = result.sets.of(set);
    if (members.empty()) continue;
    const std::vector<std::size_t> merit = metrics_by_merit(result, comparison_of(set));
    const MetricResult& best = result.metrics[merit[0]];
    const std::vector<double>& scores = best.scores[static_cast<int>(set)];
    if (scores.size() != members.size()) continue;
    std::vector<double> similar(scores.size());
    for (std::size_t i = 0; i < scores.size(); ++i) similar[i] = similarity(best.metric, scores[i]);
    auto finite_or = [](double v, double fallback) { return std::isfinite(v) ? v : fallback; };
    std::size_t most = 0, least = 0;
    for (std::size_t i = 1; i < similar.size(); ++i) {
      if (finite_or(similar[i], -INFINITY) > finite_or(similar[most], -INFINITY)) most = i;
      if (finite_or(similar[i], INFINITY) < finite_or(similar[least], INFINITY)) least = i;
    }
    std::vector<std::size_t> chosen;
    auto add = [&](std::size_t member, const std::string& kind, const MetricResult* second) {
      ViewerPageLink link;
      link.set = set;
      link.kind = kind;
      link.member = static_cast<int>(member);
      link.pair = members[member];
      link.metric = best.metric.name();
      link.score = scores[member];
      if (second) {
        link.second_metric = second->metric.name();
        link.second_score = second->scores[static_cast<int>(set)][member];
      }
      link.file = file_name(set, kind);
      links.push_back(std::move(link));
      chosen.push_back(member);
    };
    add(most, "best", nullptr);
    if (least != most) add(least, "worst", nullptr);

    // The second metric: the best of the other kind, else the second best.
    const MetricResult* second = nullptr;
    for (std::size_t k : merit) {
      if (result.metrics[k].metric.is_distance() != best.metric.is_distance()) {
        second = &result.metrics[k];
        break;
      }
    }
    if (!second && merit.size() > 1) second = &result.metrics[merit[1]];
    if (!second || second->scores[static_cast<int>(set)].size() != members.size()) continue;
    std::vector<double> other(members.size());
    for (std::size_t i = 0; i < members.size(); ++i) {
      other[i] = similarity(second->metric, second->scores[static_cast<int>(set)][i]);
    }
    const std::vector<double> r1 = rank_fractions(similar), r2 = rank_fractions(other);
    std::optional<std::size_t> disagree;
    double widest = -1.0;
    for (std::size_t i = 0; i < members.size(); ++i) {
      if (std::find(chosen.begin(), chosen.end(), i) != chosen.end()) continue;
      const double gap = std::abs(r1[i] - r2[i]);
      if (gap > widest) {
        widest = gap;
        disagree = i;
      }
    }
    if (disagree) add(*disagree, "disagree", second);
  }
  return links;
}

std::vector<ViewerPageLink> write_viewer_pages(const EvaluationResult& result,
                                               const EvaluationOptions& options,
                                               const std::string& dir,
                                               const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  std::vector<ViewerPageLink> links = choose_viewer_pairs(result);
  if (links.empty()) return links;
  const fs::path folder = fs::path(dir) / "viewers";
  ensure_output_folder(folder.string(), "the viewer pages' folder is not a folder",
                       "the viewer pages' folder");
  std::vector<std::string> all_inputs = inputs;
  all_inputs.insert(all_inputs.end(), result.take_paths.begin(), result.take_paths.end());
  for (const ViewerPageLink& link : links)
    refuse_overwriting_inputs((fs::path(dir) / link.file).string(), all_inputs);

  ClipCache clips(result, options);
  for (const ViewerPageLink& link : links) {
    const ClipPair& pair = result.sets.pairs[link.pair];
    const Motion& a = clips.clip(pair.a);
    const Motion& b = clips.clip(pair.b);
    const JointPairing joints =
        pair_joints(a.skeleton(), b.skeleton(), options.joints, options.joint_overrides);
    ViewerOptions viewer;
    // As the evaluation scored the pair: UTW where the lengths differ.
    viewer.initial = a.frame_count() == b.frame_count() ? ViewWarp::kNone : ViewWarp::kUtw;
    viewer.utw = options.utw;
    viewer.dtw = options.dtw;
    const ViewerData data =
        build_viewer_data(a, b, joints, viewer, result.clip_name(pair.a), result.clip_name(pair.b));
    const std::string title = std::string(pair_set_name(link.set)) + " pair (" + link.kind +
                              "): " + result.clip_name(pair.a) + " vs " + result.clip_name(pair.b);
    write_file_atomic((fs::path(dir) / link.file).string(), viewer_html(data, title));
  }
  return links;
}

std::string viewer_pages_html(const EvaluationResult& result,
                              const std::vector<ViewerPageLink>& pages) {
  if (pages.empty()) return {};
  std::ostringstream out;
  out << "<h2 id='viewers'>Pairs to watch</h2><p class='note'>Each link opens a self-contained 3-D "
         "viewer of the pair "
         "(written by <code>motionsim view</code>): per pair set, the pair the best metric of its "
         "comparison (lowest "
         "overlap) scores most and least similar, and the pair on which that metric and the best "
         "metric of the other "
         "kind disagree most (largest difference of rank within the set). Scores as the tests used "
         "them (distances "
         "normalised per joint), in the UTW "
      << utw_mode_name(result.utw) << " run.</p>";
  out << "<table "
         "class='viewers'><thead><tr><th>Set</th><th>Why</th><th>A</th><th>B</th><th>Scores</"
         "th><th>Viewer</th>"
         "</tr></thead><tbody>";
  for (const ViewerPageLink& link : pages) {
    const ClipPair& pair = result.sets.pairs[link.pair];
    std::string why = link.kind == "best" ? "most similar by " + link.metric
                      : link.kind == "worst"
                          ? "least similar by " + link.metric
                          : link.metric + " and " + link.second_metric + " disagree";
    constexpr const char* kLeft = "<td style='text-align:left'>";
    out << "<tr><td>" << html_escape(std::string(pair_set_name(link.set))) << "</td>" << kLeft
        << html_escape(why) << "</td>" << kLeft << html_escape(result.clip_name(pair.a)) << "</td>"
        << kLeft << html_escape(result.clip_name(pair.b)) << "</td><td>" << html_escape(link.metric)
        << " " << detail::format_fixed(link.score, 3);
    if (!link.second_metric.empty()) {
      out << ", " << html_escape(link.second_metric) << " "
          << detail::format_fixed(link.second_score, 3);
    }
    out << "</td><td><a href='" << html_escape(link.file) << "'>open viewer</a></td></tr>";
  }
  out << "</tbody></table>";
  return out.str();
}

}  // namespace motionsim
