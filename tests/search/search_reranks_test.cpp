// search_library_reranks: one distance stage reranked by every correlation
// metric gives, for each metric, exactly search_library's rerank result.

#include "motionsim/search/search_reranks.h"

#include <gtest/gtest.h>

#include <vector>

#include "motionsim/core/error.h"
#include "search/search_test_support.h"

namespace motionsim::testing {
namespace {

std::vector<Metric> correlation_metrics() {
  std::vector<Metric> out;
  for (const Metric& m : Metric::all())
    if (m.is_correlation()) out.push_back(m);
  return out;
}

void expect_same(const std::vector<SearchMatch>& a, const std::vector<SearchMatch>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].clip, b[i].clip) << "rank " << i + 1;
    EXPECT_EQ(a[i].distance, b[i].distance) << "rank " << i + 1;
    EXPECT_EQ(a[i].score.has_value(), b[i].score.has_value());
    if (a[i].score && b[i].score && !std::isnan(*a[i].score)) {
      EXPECT_EQ(*a[i].score, *b[i].score) << "rank " << i + 1;
    }
  }
}

TEST(SearchReranks, EachMetricEqualsSearchLibrarysRerank) {
  const SynthLibrary lib = synth_library(3, 4, 60);
  std::vector<ClipView> views;
  for (const ClipFeatures& f : lib.features) views.push_back(f.view());
  const SearchLibrary library(views);
  const std::vector<Metric> metrics = correlation_metrics();
  ASSERT_EQ(metrics.size(), 15u);
  for (const std::optional<double> band : {std::optional<double>(), std::optional<double>(0.3)}) {
    for (int q : {0, 5, 11}) {
      SearchOptions options;
      options.k = 3;
      options.shortlist = 7;
      options.band = band;
      options.exclude = {q};
      const RerankedSearch all = search_library_reranks(views[q], library, options, metrics);
      ASSERT_EQ(all.reranked.size(), metrics.size());
      ASSERT_EQ(all.shortlist.size(), 7u);
      // The distance stage: its first k are the plain search's result.
      SearchOptions plain = options;
      plain.shortlist = 0;
      std::vector<SearchMatch> first_k(all.shortlist.begin(), all.shortlist.begin() + 3);
      expect_same(first_k, search_library(views[q], views, plain).matches);
      for (std::size_t m = 0; m < metrics.size(); ++m) {
        SCOPED_TRACE(metrics[m].name());
        SearchOptions one = options;
        one.rerank = metrics[m];
        expect_same(all.reranked[m], search_library(views[q], views, one).matches);
      }
    }
  }
}

TEST(SearchReranks, RefusesADistanceMetricAndOptionsRerank) {
  const SynthLibrary lib = synth_library(2, 2, 40);
  std::vector<ClipView> views;
  for (const ClipFeatures& f : lib.features) views.push_back(f.view());
  const SearchLibrary library(views);
  SearchOptions options;
  const Metric angular = Metric::distance(DistanceKind::kAngular);
  EXPECT_THROW(search_library_reranks(views[0], library, options, {&angular, 1}), Error);
  options.rerank = correlation_metrics().front();
  EXPECT_THROW(search_library_reranks(views[0], library, options, correlation_metrics()), Error);
}

}  // namespace
}  // namespace motionsim::testing
