// Geometry and timetable of the recoating process (see recoater_layout.hpp).
#include "sim/process/recoater_layout.hpp"

#include "sim/geometry/triangle_mesh.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace recoat::sim {
namespace {

// Time of a rest-to-rest move over `distance` at cruise `speed` with `acceleration` (trapezoid).
double move_time(double distance, double speed, double acceleration) {
  return distance / speed + speed / acceleration;
}

std::string mm(double m) {
  std::ostringstream o;
  o << m * 1e3 << " mm";
  return o.str();
}

}  // namespace

Box RecoaterLayout::measure_region() const {
  Box b;
  b.lo_m = Vec3(domain.lo_m.x(), settings.measure.region_y0_m, -settings.layer_thickness_m);
  b.hi_m = Vec3(domain.hi_m.x(), settings.measure.region_y1_m, 0.0);
  return b;
}

Box RecoaterLayout::bed_region() const {
  Box b;
  b.lo_m = Vec3(domain.lo_m.x(), 0.0, domain.lo_m.z());
  b.hi_m = Vec3(domain.hi_m.x(), settings.job_box.length_m, 0.0);
  return b;
}

double blade_front_y_m(const RecoaterLayout& layout, double t_s) {
  return layout.blade_front_at_start_m + layout.walls[layout.blade_wall].motion.displacement_m(t_s).y();
}

RecoaterLayout layout_recoater(const ProcessSettings& p, double largest_grain_m, const std::string& where,
                               double floor_grain_diameter_m) {
  auto fail = [&](const std::string& key, const std::string& message) {
    throw SceneError(where, "process." + key, message);
  };
  const RecoaterSettings& r = p.recoater;
  const double d = p.layer_thickness_m, W = p.strip_width_m, L = p.job_box.length_m;
  if (r.slot_width_m < 2 * largest_grain_m)
    fail("recoater.slot_width_mm", "expected a slot at least two of the largest grains wide (" +
                                       mm(2 * largest_grain_m) + "), got " + mm(r.slot_width_m));
  if (!(p.measure.region_y0_m >= 0 && p.measure.region_y1_m <= L &&
        p.measure.region_y1_m > p.measure.region_y0_m))
    fail("measure.region_y_mm", "expected 0 <= y0 < y1 <= job_box.length_mm (" + mm(L) + ")");

  RecoaterLayout out;
  out.settings = p;
  out.floor_grain_diameter_m = p.job_box.rough_floor ? floor_grain_diameter_m : 0.0;
  const double floor = out.floor_grain_diameter_m;
  out.platform_top_z_m = -d - floor;
  const double tan_wall = std::tan(r.hopper_wall_angle_deg * std::numbers::pi / 180.0);
  const double hopper_top_width = r.slot_width_m + r.hopper_height_m / tan_wall;
  const double blade_front0 = -r.start_gap_m - r.slot_width_m;
  const double blade_back0 = blade_front0 - r.blade_thickness_m;
  const double blade_back_stop = L + p.job_box.wall_thickness_m + r.overtravel_m;
  out.travel_m = blade_back_stop - blade_back0;
  out.blade_front_at_start_m = blade_front0;
  if (out.travel_m < r.speed_m_s * r.speed_m_s / r.acceleration_m_s2)
    fail("recoater.acceleration_m_s2", "the pass of " + mm(out.travel_m) +
                                           " is too short to reach the cruise speed at this acceleration");
  // The return is not spreading: on a travel too short to reach its speed it peaks lower
  // (90 % of the speed a triangular profile would reach).
  out.return_speed_m_s = std::min(r.return_speed_m_s, 0.9 * std::sqrt(r.acceleration_m_s2 * out.travel_m));
  const double z_top = r.slot_height_m + r.hopper_height_m;
  const double margin_x = 0.5e-3;  // walls reach past the periodic faces so grains near them meet walls

  // Domain: behind the blade at its start to past the hopper at its stop; from below the lowest
  // platform position (grains pushed past the end wall fall out there and are counted as swept
  // past the end) to above the hopper.
  out.domain.lo_m = Vec3(0.0, blade_back0 - 0.5e-3, -p.layers * d - floor - p.job_box.platform_thickness_m - 0.2e-3);
  out.domain.hi_m = Vec3(W, blade_back_stop + r.blade_thickness_m + hopper_top_width + 0.5e-3, z_top + 1e-3);
  out.domain.periodic = {true, false, false};
  const double z_floor = out.domain.lo_m.z() - 1e-3;

  // Timetable.
  const double f = p.vibration.frequency_Hz;
  const double pass_s = move_time(out.travel_m, r.speed_m_s, r.acceleration_m_s2);
  const double return_s = move_time(out.travel_m, out.return_speed_m_s, r.acceleration_m_s2);
  double t = p.timing.settle_before_first_pass_s;
  for (int k = 0; k < p.layers; ++k) {
    LayerTimetable lt;
    lt.vibration_start_s = t;
    lt.pass_start_s = t + p.timing.prefeed_s;
    lt.pass_end_s = lt.pass_start_s + pass_s;
    lt.vibration_end_s = f > 0 ? t + std::ceil((p.timing.prefeed_s + pass_s) * f) / f : lt.pass_end_s;
    lt.measure_s = std::max(lt.pass_end_s, lt.vibration_end_s) + p.timing.settle_after_pass_s;
    // After the last pass the recoater stays where it stopped: its return changes nothing that
    // is measured, and the run ends once the swept sand has had time to fall clear.
    const bool last = k + 1 == p.layers;
    lt.return_end_s = last ? lt.measure_s : lt.measure_s + return_s;
    out.layers.push_back(lt);
    t = lt.return_end_s + p.timing.settle_before_pass_s;
  }
  out.end_time_s = out.layers.back().measure_s + p.timing.settle_after_last_pass_s;

  // Recoater motion: one speed profile over all passes and returns, a vibration window per pass.
  Motion recoater;
  SpeedProfile profile;
  profile.direction = Vec3::UnitY();
  const double ta = r.speed_m_s / r.acceleration_m_s2, tr = out.return_speed_m_s / r.acceleration_m_s2;
  for (const LayerTimetable& lt : out.layers) {
    const bool last = &lt == &out.layers.back();
    profile.knots.push_back({lt.pass_start_s, 0.0});
    profile.knots.push_back({lt.pass_start_s + ta, r.speed_m_s});
    profile.knots.push_back({lt.pass_end_s - ta, r.speed_m_s});
    profile.knots.push_back({lt.pass_end_s, 0.0});
    if (last) break;
    profile.knots.push_back({lt.measure_s, 0.0});
    profile.knots.push_back({lt.measure_s + tr, -out.return_speed_m_s});
    profile.knots.push_back({lt.return_end_s - tr, -out.return_speed_m_s});
    profile.knots.push_back({lt.return_end_s, 0.0});
  }
  recoater.add(profile);
  if (p.vibration.amplitude_m > 0 && f > 0)
    for (const LayerTimetable& lt : out.layers) {
      SinusoidalVibration v;
      v.direction = p.vibration.direction;
      v.amplitude_m = p.vibration.amplitude_m;
      v.frequency_Hz = f;
      v.start_s = lt.vibration_start_s;
      v.stop_s = lt.vibration_end_s;
      recoater.add(v);
    }

  Motion platform;
  for (int k = 1; k < p.layers; ++k) platform.add(StepDisplacement{out.layers[k - 1].measure_s, Vec3(0, 0, -d)});

  auto box_wall = [&](const std::string& name, const std::string& material, Vec3 lo, Vec3 hi, Motion m) {
    SceneWall w;
    w.name = name;
    w.kind = SceneWall::Kind::box;
    w.material = material;
    w.box_min_m = lo;
    w.box_max_m = hi;
    w.motion = std::move(m);
    out.walls.push_back(std::move(w));
    return Index(out.walls.size() - 1);
  };
  const double x0 = -margin_x, x1 = W + margin_x;
  out.platform_wall = box_wall("platform", p.job_box.material,
                               Vec3(x0, 0.0, out.platform_top_z_m - p.job_box.platform_thickness_m),
                               Vec3(x1, L, out.platform_top_z_m), platform);
  box_wall("job_box_back_wall", p.job_box.material, Vec3(x0, out.domain.lo_m.y() - 1e-3, z_floor), Vec3(x1, 0.0, 0.0), {});
  if (p.job_box.end_wall)
    box_wall("job_box_end_wall", p.job_box.material, Vec3(x0, L, z_floor), Vec3(x1, L + p.job_box.wall_thickness_m, 0.0),
             {});
  out.blade_wall = box_wall("blade", r.material, Vec3(x0, blade_back0, 0.0), Vec3(x1, blade_front0, z_top + 0.5e-3),
                            recoater);
  {
    SceneWall w;
    w.name = "hopper";
    w.kind = SceneWall::Kind::mesh;
    w.material = r.material;
    w.mesh = make_rectangle_mesh(Vec3(x0, blade_front0 + r.slot_width_m, r.slot_height_m), Vec3(x1 - x0, 0, 0),
                                 Vec3(0, r.hopper_height_m / tan_wall, r.hopper_height_m));
    w.motion = recoater;
    out.walls.push_back(std::move(w));
    out.hopper_wall = Index(out.walls.size() - 1);
  }

  // Pouring region: the upper 60 % of the hopper, kept a grain clear of its walls.
  const double z_lo = r.slot_height_m + 0.4 * r.hopper_height_m;
  const double clear = largest_grain_m;
  out.charge_region_at_start.lo_m = Vec3(0.0, blade_front0 + clear, z_lo);
  out.charge_region_at_start.hi_m =
      Vec3(W, blade_front0 + r.slot_width_m + (z_lo - r.slot_height_m) / tan_wall - clear, z_top - clear);
  return out;
}

}  // namespace recoat::sim
