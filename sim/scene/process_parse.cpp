// Reading [process] (see process_parse.hpp). Millimetres in the file, metres in the struct.
#include "sim/scene/process_parse.hpp"

#include "sim/process/recoater_layout.hpp"

#include <algorithm>

namespace recoat::sim::internal {
namespace {

constexpr double kMm = 1e-3;

bool has_type(const Scene& s, const std::string& name) {
  return std::any_of(s.particle_types.begin(), s.particle_types.end(),
                     [&](const SceneParticleType& p) { return p.name == name; });
}

std::string type_name(TableReader& t, const Scene& s, const char* key, const std::string& fallback) {
  const std::string name = t.string(key, fallback);
  if (!has_type(s, name)) {
    std::string names;
    for (const auto& p : s.particle_types) names += (names.empty() ? "" : ", ") + p.name;
    if (const toml::node* n = t.find(key)) t.fail_value(*n, key, "a particle type of this scene (" + names + ")");
    t.fail(key, "expected a particle type of this scene (" + names + "); '" + name + "' is not one");
  }
  return name;
}

}  // namespace

void read_process(TableReader& root, Scene& s) {
  auto pt = root.table("process", false);
  if (!pt) return;
  TableReader& t = *pt;
  ProcessSettings p;
  p.layers = int(t.integer("layers", 1, 1000, 5));
  p.layer_thickness_m = t.number("layer_thickness_mm", positive(), 0.28) * kMm;
  p.strip_width_m = t.number("strip_width_mm", positive(), 1.5) * kMm;
  if (auto b = t.table("job_box", false)) {
    p.job_box.length_m = b->number("length_mm", positive(), p.job_box.length_m / kMm) * kMm;
    p.job_box.wall_thickness_m = b->number("wall_thickness_mm", positive(), p.job_box.wall_thickness_m / kMm) * kMm;
    p.job_box.platform_thickness_m =
        b->number("platform_thickness_mm", positive(), p.job_box.platform_thickness_m / kMm) * kMm;
    p.job_box.material = b->string("material", p.job_box.material);
    p.job_box.rough_floor = b->boolean("rough_floor", p.job_box.rough_floor);
    p.job_box.end_wall = b->boolean("end_wall", p.job_box.end_wall);
    p.job_box.rough_floor_coverage =
        b->number("rough_floor_coverage", in_range(0, true, 0.547, false), p.job_box.rough_floor_coverage);
    b->finish();
  }
  if (auto r = t.table("recoater", false)) {
    RecoaterSettings& c = p.recoater;
    c.speed_m_s = r->number("speed_mm_s", positive(), c.speed_m_s / kMm) * kMm;
    c.acceleration_m_s2 = r->number("acceleration_m_s2", positive(), c.acceleration_m_s2);
    c.return_speed_m_s = r->number("return_speed_mm_s", positive(), c.return_speed_m_s / kMm) * kMm;
    c.blade_thickness_m = r->number("blade_thickness_mm", positive(), c.blade_thickness_m / kMm) * kMm;
    c.slot_width_m = r->number("slot_width_mm", positive(), c.slot_width_m / kMm) * kMm;
    c.slot_height_m = r->number("slot_height_mm", positive(), c.slot_height_m / kMm) * kMm;
    c.hopper_height_m = r->number("hopper_height_mm", positive(), c.hopper_height_m / kMm) * kMm;
    c.hopper_wall_angle_deg = r->number("hopper_wall_angle_deg", in_range(10, false, 90, true), c.hopper_wall_angle_deg);
    c.start_gap_m = r->number("start_gap_mm", non_negative(), c.start_gap_m / kMm) * kMm;
    c.overtravel_m = r->number("overtravel_mm", positive(), c.overtravel_m / kMm) * kMm;
    c.material = r->string("material", c.material);
    r->finish();
  }
  if (auto v = t.table("vibration", false)) {
    p.vibration.frequency_Hz = v->number("frequency_Hz", non_negative(), p.vibration.frequency_Hz);
    p.vibration.amplitude_m = v->number("amplitude_mm", non_negative(), p.vibration.amplitude_m / kMm) * kMm;
    const Vec3 d = v->vec3("direction", p.vibration.direction);
    if (!(d.norm() > 0)) v->fail_value(*v->find("direction"), "direction", "a non-zero direction");
    p.vibration.direction = d.normalized();
    v->finish();
  }
  if (auto a = t.table("sand", false)) {
    SandSettings& c = p.sand;
    c.silica_type = type_name(*a, s, "silica_type", c.silica_type);
    c.ceramsite_type = type_name(*a, s, "ceramsite_type", c.ceramsite_type);
    c.silica_mass_fraction = a->number("silica_mass_fraction", in_range(0, false, 1, false), c.silica_mass_fraction);
    c.charge_kg = a->number("charge_mg", positive(), c.charge_kg * 1e6) * 1e-6;
    c.charge_solid_fraction =
        a->number("charge_solid_fraction", in_range(0, true, 0.35, false), c.charge_solid_fraction);
    c.pour_speed_m_s = a->number("pour_speed_m_s", non_negative(), c.pour_speed_m_s);
    a->finish();
  } else {
    if (!has_type(s, p.sand.silica_type) || !has_type(s, p.sand.ceramsite_type))
      t.fail("sand", "expected a [process.sand] table naming the particle types (the defaults 'silica' and "
                     "'ceramsite' are not types of this scene)");
  }
  if (auto m = t.table("timing", false)) {
    TimingSettings& c = p.timing;
    c.settle_before_first_pass_s = m->number("settle_before_first_pass_s", non_negative(), c.settle_before_first_pass_s);
    c.settle_after_pass_s = m->number("settle_after_pass_s", non_negative(), c.settle_after_pass_s);
    c.prefeed_s = m->number("prefeed_s", non_negative(), c.prefeed_s);
    c.settle_before_pass_s = m->number("settle_before_pass_s", non_negative(), c.settle_before_pass_s);
    c.settle_after_last_pass_s = m->number("settle_after_last_pass_s", non_negative(), c.settle_after_last_pass_s);
    m->finish();
  }
  if (auto m = t.table("measure", false)) {
    MeasureSettings& c = p.measure;
    if (m->has("region_y_mm")) {
      const auto y = m->numbers("region_y_mm", any_finite(), 2);
      if (y.size() != 2 || !(y[1] > y[0]))
        m->fail_value(*m->find("region_y_mm"), "region_y_mm", "[y0, y1] with y0 < y1");
      c.region_y0_m = y[0] * kMm;
      c.region_y1_m = y[1] * kMm;
    }
    c.profile_cells = int(m->integer("profile_cells", 1, 10000, c.profile_cells));
    c.roughness_cell_m = m->number("roughness_cell_mm", positive(), c.roughness_cell_m / kMm) * kMm;
    c.bonds = m->boolean("bonds", c.bonds);
    c.bond_sample_length_m = m->number("bond_sample_length_mm", positive(), c.bond_sample_length_m / kMm) * kMm;
    m->finish();
  }
  t.finish();
  s.process = p;
}

void lay_out_process(Scene& s) {
  if (!s.process) return;
  double largest = 0;
  for (const auto& p : s.particle_types) largest = std::max(largest, p.size.max_m());
  double floor = 0;
  for (const auto& t : s.particle_types)
    if (t.name == s.process->sand.ceramsite_type) floor = t.size.mean_m();
  const RecoaterLayout layout = layout_recoater(*s.process, largest, s.where("process"), floor);
  s.domain = layout.domain;
  for (const SceneWall& w : layout.walls) s.walls.push_back(w);
  s.run.duration_s = layout.end_time_s;
  s.run.steps = 0;
}

}  // namespace recoat::sim::internal
