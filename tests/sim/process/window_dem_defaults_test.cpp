// The real-time core's sand and machine (firmware_model/window_dem.hpp, SandAndMachine) are a
// copy of the full engine's default scene: firmware_model/ cannot read scenes (it sits below
// sim/), so its defaults are written out by hand. This test keeps the copy honest: every
// value it stands for must equal the parsed built-in default scene's, exactly (they are the same
// decimal numbers, read into doubles the same way). Changing the scene without the core (or the
// other way round) fails here instead of silently moving the calibration.
#include "firmware_model/window_dem.hpp"
#include "sim/scene/scene.hpp"

#include <catch2/catch.hpp>

#include <iomanip>
#include <stdexcept>

using namespace recoat;

namespace {
const sim::SceneMaterial& material(const sim::Scene& s, const std::string& name) {
  for (const auto& m : s.materials)
    if (m.name == name) return m;
  throw std::runtime_error("no material " + name);
}
const sim::SceneInteraction& interaction(const sim::Scene& s, const std::string& a, const std::string& b) {
  for (const auto& i : s.interactions)
    if ((i.material_a == a && i.material_b == b) || (i.material_a == b && i.material_b == a)) return i;
  throw std::runtime_error("no interaction " + a + "-" + b);
}
const sim::SceneParticleType& particle_type(const sim::Scene& s, const std::string& name) {
  for (const auto& t : s.particle_types)
    if (t.name == name) return t;
  throw std::runtime_error("no particle type " + name);
}
}  // namespace

TEST_CASE("The window DEM's sand and machine are the default scene's", "[window_dem][scene]") {
  const sim::Scene scene = sim::default_scene();
  const firmware::SandAndMachine core;
  REQUIRE(scene.process);
  const sim::ProcessSettings& p = *scene.process;

  CHECK(core.silica_density_kg_m3 == material(scene, "silica").density_kg_m3);
  CHECK(core.ceramsite_density_kg_m3 == material(scene, "ceramsite").density_kg_m3);
  CHECK(core.youngs_modulus_Pa == material(scene, "silica").youngs_modulus_Pa);
  CHECK(core.youngs_modulus_Pa == material(scene, "ceramsite").youngs_modulus_Pa);
  CHECK(core.poisson_ratio == material(scene, "silica").poisson_ratio);
  CHECK(core.poisson_ratio == material(scene, "ceramsite").poisson_ratio);
  CHECK(core.steel_youngs_modulus_Pa == material(scene, "steel").youngs_modulus_Pa);
  CHECK(core.steel_poisson_ratio == material(scene, "steel").poisson_ratio);

  for (const char* pair : {"silica", "ceramsite"}) {
    INFO("grain pair with " << pair);
    CHECK(core.restitution == interaction(scene, "silica", pair).restitution);
    CHECK(core.sliding_friction == interaction(scene, "silica", pair).sliding_friction);
    CHECK(core.restitution == interaction(scene, pair, "steel").restitution);
    CHECK(core.steel_sliding_friction == interaction(scene, pair, "steel").sliding_friction);
  }
  CHECK(core.ceramsite_rolling_friction == interaction(scene, "ceramsite", "ceramsite").rolling_friction);

  for (const char* type : {"silica", "ceramsite"}) {
    INFO("particle type " << type);
    CHECK(core.min_diameter_mm * 1e-3 == Approx(particle_type(scene, type).size.min_m()).epsilon(1e-12));
    CHECK(core.max_diameter_mm * 1e-3 == Approx(particle_type(scene, type).size.max_m()).epsilon(1e-12));
  }

  CHECK(core.blade_thickness_mm * 1e-3 == Approx(p.recoater.blade_thickness_m).epsilon(1e-12));
  CHECK(core.slot_width_mm * 1e-3 == Approx(p.recoater.slot_width_m).epsilon(1e-12));
  CHECK(core.slot_height_mm * 1e-3 == Approx(p.recoater.slot_height_m).epsilon(1e-12));
  CHECK(p.job_box.rough_floor);
  CHECK(core.floor_coverage == p.job_box.rough_floor_coverage);
  // The rough floor's grains are the ceramsite's number-mean diameter (sim/process/recoating_run.cpp):
  // a derived number, written out to 7 digits, hence 1e-6 rather than exact.
  INFO("ceramsite number-mean diameter, m: " << std::setprecision(12) << particle_type(scene, "ceramsite").size.mean_m());
  CHECK(core.floor_grain_diameter_mm * 1e-3 == Approx(particle_type(scene, "ceramsite").size.mean_m()).epsilon(1e-6));
  CHECK(-core.gravity_m_s2 == scene.effects.gravity_m_s2.z());
}
