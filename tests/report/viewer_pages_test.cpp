// Choosing the report's viewer pages (on hand-made scores whose best, worst
// and most-disagreed pairs are known), and `evaluate --report` writing and
// linking them.

#include "motionsim/report/viewer_pages.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>

#include "support/test_data.h"

namespace motionsim::testing {
namespace {

MetricResult metric_with(const Metric& metric, double alignment_overlap, double similarity_overlap,
                         const PairSets& sets, const std::function<double(PairSet, int)>& score) {
  MetricResult m;
  m.metric = metric;
  m.comparisons[static_cast<int>(Comparison::kAlignment)].overlap.value = alignment_overlap;
  m.comparisons[static_cast<int>(Comparison::kSimilarity)].overlap.value = similarity_overlap;
  for (PairSet set : kAllPairSets) {
    for (std::size_t i = 0; i < sets.of(set).size(); ++i) {
      m.scores[static_cast<int>(set)].push_back(score(set, static_cast<int>(i)));
    }
  }
  return m;
}

EvaluationResult hand_made_result() {
  EvaluationResult result;
  result.sets = build_pair_sets(2);
  // Kendall-displacement: best for alignment (overlap 0.1), scores rising
  // with the member index. Angular distance: best for similarity (0.05),
  // distances rising with the index too, i.e. the reverse order of
  // similarity. Pearson-Euler: worst everywhere.
  result.metrics.push_back(metric_with(*Metric::parse("kendall-displacement"), 0.1, 0.3,
                                       result.sets, [](PairSet, int i) { return 0.01 * i; }));
  result.metrics.push_back(metric_with(Metric::distance(DistanceKind::kAngular), 0.2, 0.05,
                                       result.sets, [](PairSet, int i) { return 1.0 + i; }));
  result.metrics.push_back(metric_with(*Metric::parse("pearson-euler"), 0.4, 0.4, result.sets,
                                       [](PairSet, int i) { return -0.01 * i; }));
  return result;
}

// An ASCII FBX file of a three-joint chain (Root, Mid, End) with two takes:
// "Idle", 4 frames, nothing animated; "Act", `frames` frames at 120 fps, Mid
// and End rotating about X and Z with a key on every frame (phase `phase`,
// so that the takes differ).
std::string two_take_chain_fbx(int frames, double phase) {
  constexpr long long kTicks120 = 384884650;  // one frame at 120 fps
  std::ostringstream objects, connections;
  objects.precision(17);
  auto model = [&](int id, const char* name, int parent, double y) {
    objects << "\tModel: " << id << ", \"Model::" << name
            << "\", \"LimbNode\" {\n\t\tProperties70:  {\n"
            << "\t\t\tP: \"Lcl Translation\", \"Lcl Translation\", \"\", \"A\",0," << y
            << ",0\n\t\t}\n\t}\n";
    connections << "\tC: \"OO\"," << id << "," << parent << "\n";
  };
  auto stack = [&](int id, const char* name, int stop_frame) {
    objects << "\tAnimationStack: " << id << ", \"AnimStack::" << name
            << "\", \"\" {\n\t\tProperties70:  {\n"
            << "\t\t\tP: \"LocalStart\", \"KTime\", \"Time\", \"\",0\n"
            << "\t\t\tP: \"LocalStop\", \"KTime\", \"Time\", \"\"," << stop_frame * kTicks120
            << "\n\t\t}\n\t}\n"
            << "\tAnimationLayer: " << id + 1 << ", \"AnimLayer::Base\", \"\" {\n\t}\n";
    connections << "\tC: \"OO\"," << id + 1 << "," << id << "\n";
  };
  auto rotation_node = [&](int id, int layer, int model_id) {
    objects << "\tAnimationCurveNode: " << id << ", \"AnimCurveNode::R\", \"\" {\n\t}\n";
    connections << "\tC: \"OO\"," << id << "," << layer << "\n\tC: \"OP\"," << id << "," << model_id
                << ", \"Lcl Rotation\"\n";
  };
  auto curve = [&](int id, int node, char axis, double frequency) {
    objects << "\tAnimationCurve: " << id << ", \"AnimCurve::\", \"\" {\n\t\tKeyTime: *" << frames
            << " {\n\t\t\ta: ";
    for (int f = 0; f < frames; ++f) objects << (f ? "," : "") << f * kTicks120;
    objects << "\n\t\t}\n\t\tKeyValueFloat: *" << frames << " {\n\t\t\ta: ";
    for (int f = 0; f < frames; ++f)
      objects << (f ? "," : "") << 40.0 * std::sin(frequency * f / 120.0 + phase);
    objects << "\n\t\t}\n\t}\n";
    connections << "\tC: \"OP\"," << id << "," << node << ", \"d|" << axis << "\"\n";
  };
  model(1, "Root", 0, 0.0);
  model(2, "Mid", 1, 10.0);
  model(3, "End", 2, 10.0);
  stack(100, "Idle", 3);
  stack(110, "Act", frames - 1);
  rotation_node(200, 111, 2);
  curve(300, 200, 'X', 7.0);
  curve(301, 200, 'Z', 3.0);
  rotation_node(210, 111, 3);
  curve(310, 210, 'X', 5.0);
  curve(311, 210, 'Z', 11.0);
  return "; FBX 7.4.0 project file\nGlobalSettings:  {\n\tProperties70:  {\n\t\tP: \"TimeMode\", "
         "\"enum\", \"\", \"\",1\n"
         "\t}\n}\nObjects:  {\n" +
         objects.str() + "}\nConnections:  {\n" + connections.str() + "}\n";
}

TEST(ChooseViewerPairs, BestWorstAndDisagreePerSet) {
  const EvaluationResult result = hand_made_result();
  const std::vector<ViewerPageLink> links = choose_viewer_pairs(result);
  ASSERT_EQ(links.size(), 12u);  // three per set
  const int aligned_size = static_cast<int>(result.sets.of(PairSet::kAligned).size());  // 12
  // Aligned: best metric kendall-displacement; most similar = highest score
  // = last member, least = first. The other kind's best is angular, whose
  // ranks are the reverse: |r1 - r2| = |2 r1 - 1| is largest at the ends
  // (taken) and next at members 1 and n - 2; the first of those wins.
  EXPECT_EQ(links[0].set, PairSet::kAligned);
  EXPECT_EQ(links[0].kind, "best");
  EXPECT_EQ(links[0].member, aligned_size - 1);
  EXPECT_EQ(links[0].metric, "kendall-displacement");
  EXPECT_DOUBLE_EQ(links[0].score, 0.01 * (aligned_size - 1));
  EXPECT_EQ(links[1].kind, "worst");
  EXPECT_EQ(links[1].member, 0);
  EXPECT_EQ(links[2].kind, "disagree");
  EXPECT_EQ(links[2].member, 1);
  EXPECT_EQ(links[2].second_metric, "angular");
  EXPECT_DOUBLE_EQ(links[2].second_score, 2.0);
  EXPECT_EQ(links[2].file, "viewers/aligned-disagree.html");
  EXPECT_EQ(links[2].pair, result.sets.of(PairSet::kAligned)[1]);
  // Similar: best metric angular (a distance): most similar = smallest
  // distance = first member; the other kind's best for similarity is
  // kendall-displacement (0.3 < 0.4).
  const ViewerPageLink& similar_best = links[6];
  EXPECT_EQ(similar_best.set, PairSet::kSimilar);
  EXPECT_EQ(similar_best.kind, "best");
  EXPECT_EQ(similar_best.metric, "angular");
  EXPECT_EQ(similar_best.member, 0);
  EXPECT_EQ(links[7].member, static_cast<int>(result.sets.of(PairSet::kSimilar).size()) - 1);
  EXPECT_EQ(links[8].second_metric, "kendall-displacement");
  EXPECT_EQ(links[8].member, 1);
  // Distinct pages per set, with distinct file names overall.
  std::set<std::string> files;
  for (const ViewerPageLink& link : links) files.insert(link.file);
  EXPECT_EQ(files.size(), links.size());
}

TEST(ChooseViewerPairs, OnlyOneKindUsesTheSecondBest) {
  EvaluationResult result = hand_made_result();
  result.metrics.erase(result.metrics.begin() + 1);  // no distance left
  const std::vector<ViewerPageLink> links = choose_viewer_pairs(result);
  ASSERT_EQ(links.size(), 12u);
  EXPECT_EQ(links[2].second_metric, "pearson-euler");
}

TEST(ChooseViewerPairs, NoMetricsNoPages) {
  EvaluationResult result;
  result.sets = build_pair_sets(2);
  EXPECT_TRUE(choose_viewer_pairs(result).empty());
  EXPECT_EQ(viewer_pages_html(result, {}), "");
}

TEST(EvaluateReport, WritesAndLinksViewerPages) {
  TempDir dir;
  const CliResult synth =
      run_cli("synth --out '" + dir.file("takes") + "' --movements 2 --frames 40 --seed 3");
  ASSERT_EQ(synth.exit_code, 0) << synth.err;
  const std::string report = dir.file("report");
  const CliResult r = run_cli("evaluate '" + dir.file("takes") + "' --report '" + report +
                              "' --bootstrap 0 --no-timing");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("viewer pages"), std::string::npos);
  const std::string html = read_text_file(std::filesystem::path(report) / "report.html");
  const std::regex link("href='(viewers/[a-z-]+\\.html)'");
  std::set<std::string> linked;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), link); it != std::sregex_iterator();
       ++it) {
    linked.insert((*it)[1]);
  }
  EXPECT_EQ(linked.size(), 12u);  // three per pair set
  std::set<std::string> written;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::path(report) / "viewers")) {
    written.insert("viewers/" + entry.path().filename().string());
    const std::string page = read_text_file(entry.path());
    EXPECT_NE(page.find("\"format\":\"motionsim-viewer\""), std::string::npos) << entry.path();
  }
  EXPECT_EQ(written, linked);
}

TEST(EvaluateReport, ViewerPagesShowTheChosenTake) {
  // Every file's first take ("Idle") has 4 frames, the evaluated one ("Act")
  // 40 to 65: every clip on every page (takes, and clips aligned onto a take)
  // must have the length of an "Act" take.
  TempDir dir;
  const std::string takes = dir.file("takes");
  std::filesystem::create_directories(takes);
  for (int m = 0; m < 2; ++m) {
    for (int t = 0; t < 3; ++t) {
      const std::string name =
          std::string(m == 0 ? "Wave" : "Nod") + "_0" + std::to_string(t + 1) + ".fbx";
      write_text_file((std::filesystem::path(takes) / name).string(),
                      two_take_chain_fbx(40 + 5 * (3 * m + t), 0.7 * t + 2.0 * m));
    }
  }
  const std::string report = dir.file("report");
  const CliResult r = run_cli("evaluate '" + takes + "' --take Act --joints all --report '" +
                              report + "' --bootstrap 0 --no-timing");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::set<int> act_lengths = {40, 45, 50, 55, 60, 65};
  const std::regex frames("\"frames\":([0-9]+)");
  int pages = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::path(report) / "viewers")) {
    const std::string page = read_text_file(entry.path());
    int clips = 0;
    for (auto it = std::sregex_iterator(page.begin(), page.end(), frames);
         it != std::sregex_iterator(); ++it) {
      EXPECT_EQ(act_lengths.count(std::stoi((*it)[1])), 1u) << entry.path() << ": " << (*it)[0];
      ++clips;
    }
    EXPECT_GE(clips, 2) << entry.path();
    ++pages;
  }
  EXPECT_EQ(pages, 12);
}

}  // namespace
}  // namespace motionsim::testing
