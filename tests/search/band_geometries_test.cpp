// The lazily built band geometries against make_geometry built eagerly: the
// same usability for every length, the same geometry on first use from
// several threads, and the sufficient condition never claiming a clip
// whose band does not connect or does not fit.

#include "search/band_geometries.h"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

namespace motionsim::detail::clip_mode {
namespace {

TEST(BandGeometries, CertainlyUsableImpliesUsable) {
  int certain = 0;
  int checked = 0;
  for (int m = 1; m <= 90; m += 1) {
    for (int n : {1, 2, 3, 7, 16, 30, 45, 89, 150, 400}) {
      for (const std::optional<double> band :
           {std::optional<double>{}, std::optional<double>{0.01}, std::optional<double>{0.05},
            std::optional<double>{0.1}, std::optional<double>{0.3}}) {
        const bool usable = make_geometry(m, n, band).usable;
        if (certainly_usable(m, n, band)) {
          ASSERT_TRUE(usable) << m << " x " << n << " band " << band.value_or(-1.0);
          ++certain;
        }
        ++checked;
      }
    }
  }
  // The condition decides most pairs without building them.
  EXPECT_GT(certain, checked * 3 / 4) << certain << " of " << checked;
  EXPECT_LT(certain, checked);  // and some (narrow bands of unequal lengths) are built
}

TEST(BandGeometries, LazyTableAgreesWithEagerGeometries) {
  std::vector<int> lengths;
  for (int m = 2; m <= 300; m += 7) lengths.push_back(m);
  lengths.push_back(5);  // repeats allowed
  lengths.push_back(5);
  const int n = 40;
  const double band = 0.05;
  BandGeometries table(lengths, n, band);
  for (const int m : lengths) EXPECT_EQ(table.usable(m), make_geometry(m, n, band).usable) << m;
  // Every length asked for by four threads at once: one geometry each,
  // equal to the eager one.
  std::vector<std::thread> threads;
  std::vector<std::vector<const BandGeometry*>> seen(4);
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (const int m : lengths) seen[t].push_back(&table.at(m));
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (std::size_t k = 0; k < lengths.size(); ++k) {
    for (int t = 1; t < 4; ++t) EXPECT_EQ(seen[t][k], seen[0][k]);
    const BandGeometry eager = make_geometry(lengths[k], n, band);
    const BandGeometry& lazy = *seen[0][k];
    ASSERT_EQ(lazy.usable, eager.usable) << lengths[k];
    EXPECT_EQ(lazy.band.lo, eager.band.lo);
    EXPECT_EQ(lazy.band.hi, eager.band.hi);
    EXPECT_EQ(lazy.row_lo, eager.row_lo);
    EXPECT_EQ(lazy.row_hi, eager.row_hi);
    EXPECT_EQ(lazy.qseg_lo, eager.qseg_lo);
    EXPECT_EQ(lazy.qseg_hi, eager.qseg_hi);
  }
}

}  // namespace
}  // namespace motionsim::detail::clip_mode
