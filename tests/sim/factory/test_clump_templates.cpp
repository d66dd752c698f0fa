// Clump templates: normalised to equivalent diameter 1, reproducible from their seed, and
// irregular but connected (a grain must be one rigid piece).
#include "sim/factory/clump_templates.hpp"

#include "firmware_model/window_dem.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace recoat::sim;

namespace {

// True if the element spheres form one connected cluster (overlap graph).
bool connected(const ClumpShape& c) {
  const std::size_t n = c.element_count();
  std::vector<int> seen(n, 0);
  std::vector<std::size_t> stack{0};
  seen[0] = 1;
  while (!stack.empty()) {
    const std::size_t i = stack.back();
    stack.pop_back();
    for (std::size_t j = 0; j < n; ++j) {
      if (seen[j]) continue;
      const double d = (c.element_offsets_m[i] - c.element_offsets_m[j]).norm();
      if (d < c.element_radii_m[i] + c.element_radii_m[j]) {
        seen[j] = 1;
        stack.push_back(j);
      }
    }
  }
  for (int s : seen)
    if (!s) return false;
  return true;
}

}  // namespace

TEST_CASE("A silica-like clump has the requested elements, equivalent diameter 1, and is one "
          "connected piece") {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    const ClumpShape c = make_silica_like_clump(15, seed);
    CHECK(c.element_count() == 15);
    // Exactly 1 by construction (the template is rescaled by its own integrated volume).
    CHECK(c.equivalent_diameter_m() == Approx(1.0).epsilon(1e-12));
    CHECK(connected(c));
    // Irregular: not a sphere, so its principal moments differ by more than grid noise (0.3 %,
    // clump_shape.hpp).
    const Vec3 I = c.principal_inertia_per_density;
    CHECK(I.maxCoeff() / I.minCoeff() > 1.02);
    // A compact lump, not a chain: the bounding sphere stays within twice the equal-volume one.
    CHECK(c.bounding_radius_m() < 1.0);
  }
}

TEST_CASE("The same elements and seed give the same clump; another seed gives another") {
  const ClumpShape a = make_silica_like_clump(15, 7), b = make_silica_like_clump(15, 7);
  const ClumpShape c = make_silica_like_clump(15, 8);
  REQUIRE(a.element_count() == b.element_count());
  for (std::size_t k = 0; k < a.element_count(); ++k) {
    CHECK(a.element_offsets_m[k] == b.element_offsets_m[k]);
    CHECK(a.element_radii_m[k] == b.element_radii_m[k]);
  }
  CHECK(a.element_offsets_m[1] != c.element_offsets_m[1]);
}

TEST_CASE("A template scaled by d has equivalent diameter d") {
  const ClumpShape c = make_silica_like_clump(15, 1).scaled(0.151e-3);
  CHECK(c.equivalent_diameter_m() == Approx(0.151e-3).epsilon(1e-12));
}

TEST_CASE("A clump template from given spheres is normalised to equivalent diameter 1") {
  // Two overlapping spheres of radius 2 (arbitrary units), 2 apart.
  const ClumpShape c = make_clump_template("pair", {Vec3(0, 0, 0), Vec3(2, 0, 0)}, {2.0, 2.0});
  CHECK(c.equivalent_diameter_m() == Approx(1.0).epsilon(1e-12));
  CHECK(c.element_count() == 2);
}

TEST_CASE("A silica-like clump with an impossible element count is refused") {
  CHECK_THROWS_WITH(make_silica_like_clump(0, 1), Catch::Contains("elements must be in [1, 200]"));
}

TEST_CASE("The window's silica stand-in is as high as the default sand's clumps lying flat") {
  // firmware_model/window_dem.hpp, silica_sphere_scale: a silica sphere in the window is the
  // height of a clump lying on its broad face, its extent along its shortest principal axis,
  // averaged over the default scene's six templates (15 elements, seeds 1..6,
  // sim/scene/default_scene.toml). If the clump generator or the scene's templates change, this
  // fails and the window's default (and its calibration) must follow. 0.005: the setting is
  // quoted to two decimals.
  // Its length, for the dimer stand-in (silica_dimer_length, kSilicaClumpLength), is their
  // extent along the longest principal axis, averaged the same way; 0.005 as above.
  double sum = 0, sum_longest = 0;
  for (int v = 0; v < 6; ++v) {
    const ClumpShape c = make_silica_like_clump(15, 1 + std::uint64_t(v));
    double shortest = 1e9, longest = 0;
    for (int k = 0; k < 3; ++k) {
      double lo = 1e9, hi = -1e9;
      for (std::size_t i = 0; i < c.element_count(); ++i) {
        lo = std::min(lo, c.element_offsets_m[i][k] - c.element_radii_m[i]);
        hi = std::max(hi, c.element_offsets_m[i][k] + c.element_radii_m[i]);
      }
      shortest = std::min(shortest, hi - lo);
      longest = std::max(longest, hi - lo);
    }
    CHECK(shortest < 1.0);  // every template is flatter than its equal-volume sphere
    CHECK(longest > 1.0);   // and longer
    sum += shortest / c.equivalent_diameter_m();
    sum_longest += longest / c.equivalent_diameter_m();
  }
  CHECK(sum / 6 == Approx(recoat::firmware::WindowSettings{}.silica_sphere_scale).margin(0.005));
  CHECK(sum_longest / 6 == Approx(recoat::firmware::kSilicaClumpLength).margin(0.005));
}
