#include "adam/robot_spec.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "test_robots.hpp"

namespace adam {
namespace {

using test::mod;

TEST(RobotSpec, FromModulesSortsIntoCanonicalPreorder) {
  // Given out of face order: Hc at P7 before Hb at P3.
  const RobotSpec r = RobotSpec::from_modules({mod("Ha", -1), mod("Hc", 0, 7), mod("Hb", 0, 3), mod("Hd", 2, 9)});
  ASSERT_EQ(r.size(), 4u);
  // Input index 2 is Hb, so Hd hangs from Hb: preorder Ha, Hb, Hd, Hc.
  EXPECT_EQ(r[1].name, "Hb");
  EXPECT_EQ(r[2].name, "Hd");
  EXPECT_EQ(r[3].name, "Hc");
  EXPECT_EQ(r[2].parent, 1);
  EXPECT_EQ(r[3].parent, 0);
  EXPECT_EQ(r[0].subtree_size, 4);
  EXPECT_EQ(r[1].subtree_size, 2);
  EXPECT_EQ(r.find("Hd"), 2);
  EXPECT_EQ(r.find("Hz"), -1);
  EXPECT_EQ(r.tree_depth(), 2);
  EXPECT_EQ(r.depth(2), 2);
  EXPECT_EQ(r.children(0), (std::vector<int>{1, 3}));
}

TEST(RobotSpec, RejectsMalformedTrees) {
  EXPECT_THROW(RobotSpec::from_modules({mod("Ha", 0)}), std::invalid_argument);
  EXPECT_THROW(RobotSpec::from_modules({mod("Ha", -1), mod("Hb", 5)}), std::invalid_argument);
  EXPECT_THROW(RobotSpec::from_modules({mod("Ha", -1), mod("Hb", 0, 5), mod("Hc", 0, 5)}), std::invalid_argument);
  EXPECT_THROW(RobotSpec::from_modules({mod("Ha", -1), mod("Hb", 0, 9, 0), mod("Hc", 1, 0)}), std::invalid_argument);
  EXPECT_THROW(RobotSpec::from_modules({mod("Ha", -1), mod("Ha", 0)}), std::invalid_argument);
  EXPECT_THROW(RobotSpec::from_modules({mod("Ha", -1), mod("Hb", 2), mod("Hc", 1)}), std::invalid_argument);
}

TEST(RobotSpec, DeepChainsNeedNoRecursion) {
  std::vector<Module> ms;
  const int n = 200000;
  for (int i = 0; i < n; ++i) ms.push_back(mod("H" + std::to_string(i), i - 1));
  const RobotSpec r = RobotSpec::from_modules(std::move(ms));
  EXPECT_EQ(r.tree_depth(), n - 1);
  EXPECT_EQ(r[0].subtree_size, n);
}

}  // namespace
}  // namespace adam
