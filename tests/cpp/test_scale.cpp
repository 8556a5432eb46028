// SPDX-License-Identifier: MIT
// Building large robots: the grid of near pairs against a double loop, and a lattice of thousands
// of latched modules built with every latch and every overlap check of the small cases.
#include <doctest/doctest.h>

#include <random>
#include <string>

#include "near_pairs.h"
#include "ussr/description.h"
#include "ussr/error.h"
#include "ussr/world.h"

using namespace ussr;

TEST_CASE("near_pairs finds every pair a double loop finds, in its order") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double range : {0.05, 0.2, 0.7}) {
    std::vector<Eigen::Vector3d> pts;
    std::vector<int> owner;
    for (int i = 0; i < 400; ++i) pts.emplace_back(u(rng), u(rng), 0.2 * u(rng)), owner.push_back(i / 2);
    std::vector<std::pair<int, int>> brute;
    for (size_t i = 0; i < pts.size(); ++i)
      for (size_t j = 0; j < pts.size(); ++j)
        if (owner[i] < owner[j] && (pts[i] - pts[j]).norm() <= range) brute.emplace_back(owner[i], owner[j]);
    std::sort(brute.begin(), brute.end());
    brute.erase(std::unique(brute.begin(), brute.end()), brute.end());
    const auto near = near_pairs(pts, owner, range);
    CHECK(std::is_sorted(near.begin(), near.end()));
    // a superset: every close pair is there (cells also give some farther ones)
    CHECK(std::includes(near.begin(), near.end(), brute.begin(), brute.end()));
  }
}

TEST_CASE("a 40 x 40 lattice of ATRON modules is built with all its latches, and overlaps are still found") {
  std::string mods;
  int n = 0;
  for (int x = 0; x < 40; ++x)
    for (int y = 0; y < 40; ++y)
      if ((x + y) % 2 == 0)
        mods += "<module name=\"m" + std::to_string(n++) + "\" cell=\"" + std::to_string(x) + " " + std::to_string(y) +
                " 0\"/>";
  World w(parse_description("<ussr><world gravity=\"0\"/><robot>" + mods + "</robot></ussr>"));
  // each module latches to its diagonal neighbours in the plane: 2 * 19 * 39 pairs... counted directly
  int expect = 0;
  for (int x = 0; x < 40; ++x)
    for (int y = 0; y < 40; ++y)
      if ((x + y) % 2 == 0) expect += (x + 1 < 40 && y + 1 < 40) + (x + 1 < 40 && y >= 1);
  CHECK(static_cast<int>(w.connections().size()) == expect);
  // the last module placed on top of the first is still reported, naming both
  const std::string twice = mods + "<module name=\"again\" cell=\"0 0 0\"/>";
  CHECK_THROWS_WITH_AS(parse_description("<ussr><robot>" + twice + "</robot></ussr>"),
                       doctest::Contains("module 'again' overlaps module 'm0'"), DescriptionError);
}
