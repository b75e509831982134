// The new FBX reader against the path the library had before it (Assimp),
// on all 48 takes: global joint positions on every frame.

#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>

#include "motionsim/io/fbx.h"
#include "motionsim/skeleton/forward_kinematics.h"
#include "support/test_data.h"
#if MOTIONSIM_HAVE_ASSIMP
#include "assimp_reference.h"
#endif

namespace motionsim {
namespace {

TEST(FbxAgainstAssimp, GlobalPositionsAgreeOnEveryFrameOfAllTakes) {
#if !MOTIONSIM_HAVE_ASSIMP
  if (testing::running_under_ci())
    FAIL() << "Assimp (libassimp-dev) was not found at configure time";
  GTEST_SKIP() << "Assimp (libassimp-dev) not found at configure time: comparison with the former "
                  "Assimp path skipped";
#else
  MOTIONSIM_REQUIRE_BCU_DATA();
  const auto files = testing::bcu_fbx_files();
  ASSERT_EQ(files.size(), 48u);
  double worst = 0.0;
  for (const auto& file : files) {
    SCOPED_TRACE(file.filename().string());
    const Motion motion = read_fbx_file(file.string());
    const testing::assimpref::Take take =
        testing::assimpref::load_take(file.string(), motion.frame_count());
    std::vector<Eigen::Vector3d> positions(motion.joint_count());
    double file_worst = 0.0;
    for (int f = 0; f < motion.frame_count(); ++f) {
      compute_global_positions(motion, f, positions);
      for (int j = 0; j < motion.joint_count(); ++j) {
        const auto it = take.positions.find(motion.skeleton().name(j));
        ASSERT_NE(it, take.positions.end()) << motion.skeleton().name(j);
        file_worst = std::max(file_worst, (positions[j] - it->second[f]).norm());
      }
    }
    EXPECT_LE(file_worst, 1e-4);  // cm
    worst = std::max(worst, file_worst);
  }
  std::cout << "largest position difference to the Assimp path over the 48 takes: " << worst
            << " cm\n";
#endif
}

}  // namespace
}  // namespace motionsim
