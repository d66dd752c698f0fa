// The recoating job in the full engine (see recoating_run.hpp): builds the scene, pours the
// hopper's charge, and steps the engine through the layout's timetable, acting at its events:
// measuring each layer, dropping the platform with the bed on it, topping up the hopper.
#include "sim/process/recoating_run.hpp"

#include "sim/analysis/bond_analysis.hpp"
#include "sim/factory/insertion.hpp"
#include "sim/output/paraview_writer.hpp"
#include "sim/process/mass_account.hpp"
#include "sim/process/recoater_layout.hpp"
#include "sim/process/rough_floor.hpp"
#include "sim/scene/build_scene.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <sstream>

namespace recoat::sim {
namespace {

// The most one batch pours: the pouring region filled to the charge's loose solid fraction (the
// next batch follows when this one has fallen).
double batch_room_kg(const Engine& engine, const GrainSource& source, const RecoaterLayout& layout) {
  return layout.settings.sand.charge_solid_fraction * layout.charge_region_at_start.volume_m3() *
         engine.world().materials.material(source.types().front().material).density_kg_m3;
}

// Pours up to `missing_kg` of sand into the hopper at its current position as a loose cloud
// falling at the pour speed (RSA placement, insertion.hpp). Returns what was placed.
InsertionReport pour(Engine& engine, GrainSource& source, const RecoaterLayout& layout, double missing_kg,
                     const std::string& name) {
  const World& w = engine.world();
  InsertionSettings settings;
  settings.name = name;
  const Vec3 shift = w.walls.current_displacement_m(layout.hopper_wall);
  settings.region.lo_m = layout.charge_region_at_start.lo_m + shift;
  settings.region.hi_m = layout.charge_region_at_start.hi_m + shift;
  settings.velocity_m_s = Vec3(0, 0, -layout.settings.sand.pour_speed_m_s);
  settings.max_attempts_per_body = 200;
  InsertionTarget target;
  target.kind = InsertionTarget::Kind::mass;
  target.value = std::min(missing_kg, batch_room_kg(engine, source, layout));
  return insert_at_once(engine, source, settings, target);
}

std::string fmt(double v, int precision = 4) {
  std::ostringstream o;
  o.precision(precision);
  o << v;
  return o.str();
}

}  // namespace

RecoatingResult run_recoating(const Scene& scene, const RecoatingRunOptions& options) {
  if (!scene.process)
    throw SceneError(scene.origin, "process",
                     "expected a [process] table (job box, recoater, layers) for a recoating run");
  const ProcessSettings& p = *scene.process;
  const auto wall_start = std::chrono::steady_clock::now();
  RecoatingResult result;
  auto say = [&](const std::string& line) {
    result.log.push_back(line);
    if (options.log) options.log(line);
  };

  Scene s = scene;
  s.engine.threads = std::max(1, options.threads);
  BuiltScene built = build_scene(s);
  for (const auto& line : built.log) say(line);
  double largest = 0;
  for (const auto& t : s.particle_types) largest = std::max(largest, t.size.max_m());
  Engine& engine = built.engine;
  const World& world = engine.world();
  const ParticleType& silica = built.particle_types.at(p.sand.silica_type);
  const ParticleType& ceramsite = built.particle_types.at(p.sand.ceramsite_type);
  const RecoaterLayout layout = layout_recoater(p, largest, s.where("process"), ceramsite.size.mean_m());
  if (layout.floor_grain_diameter_m > 0) {
    std::mt19937_64 floor_rng(s.seed * 0x9E3779B97F4A7C15ull + 0xF100);
    Box area = layout.bed_region();
    const RoughFloorReport f = glue_rough_floor(engine, ceramsite.material, layout.floor_grain_diameter_m, area,
                                                layout.platform_top_z_m, p.job_box.rough_floor_coverage, floor_rng);
    say("rough floor: " + std::to_string(f.grains) + " fixed grains of " + fmt(layout.floor_grain_diameter_m * 1e3) +
        " mm, coverage " + fmt(f.coverage, 3));
  }
  // The sand's seed derives from the scene's master seed like an insertion's would.
  GrainSource source({silica, ceramsite}, {p.sand.silica_mass_fraction, 1 - p.sand.silica_mass_fraction},
                     s.seed * 0x9E3779B97F4A7C15ull + 0x5A4D);
  double charged_kg = 0;
  std::uint64_t charged_bodies = 0;
  auto pour_batch = [&](const std::string& why) {
    const double in_hopper = account_mass(world, layout, charged_kg, charged_bodies).in_hopper_kg;
    const double missing = p.sand.charge_kg - in_hopper;
    if (missing <= silica.density_kg_m3 * 1e-12) return;  // full (to well under a grain)
    const InsertionReport r = pour(engine, source, layout, missing, why);
    charged_kg += r.mass_kg;
    charged_bodies += r.bodies;
  };

  // The first charge is poured a batch every pour interval until shortly before the first pass
  // (the loop below). A charge that even full batches cannot pour in that time is refused here,
  // before the run, rather than run on less sand than asked.
  const double pour_interval_s = 1e-3;  // a batch falls clear of the pouring region in ~1 ms
  const double first_pass_s = layout.layers.front().pass_start_s;
  const double pour_until_s = first_pass_s - 2e-3;
  {
    const double batches = pour_until_s > 0 ? std::ceil(pour_until_s / pour_interval_s) : 0;
    const double room_kg = batch_room_kg(engine, source, layout);
    const double most_kg = batches * room_kg;
    if (p.sand.charge_kg > most_kg)
      throw SceneError(s.where("process.sand.charge_mg"), "process.sand.charge_mg",
                       "a charge of " + fmt(p.sand.charge_kg * 1e6) + " mg cannot be poured before the first pass: " +
                           fmt(batches, 3) + " batches (one every " + fmt(pour_interval_s * 1e3) + " ms until " +
                           fmt(pour_until_s * 1e3) + " ms) of at most " + fmt(room_kg * 1e6) +
                           " mg each hold " + fmt(most_kg * 1e6) +
                           " mg; lengthen process.timing.settle_before_first_pass_s or lower the charge");
  }
  bool first_charge_checked = false;

  LayerMeasureSettings measure;
  measure.region = layout.measure_region();
  measure.profile_cells_along_y = p.measure.profile_cells;
  measure.roughness_cell_mm = p.measure.roughness_cell_m * 1e3;
  measure.silica_materials = {silica.material};
  measure.nominal_silica_mass_fraction = p.sand.silica_mass_fraction;

  std::unique_ptr<ParaViewWriter> writer;
  if (options.write_output && std::count(built.output.formats.begin(), built.output.formats.end(), "vtk")) {
    const std::string dir = options.output_directory.empty() ? built.output.directory : options.output_directory;
    writer = std::make_unique<ParaViewWriter>(dir, built.name.empty() ? "run" : built.name);
  }
  const std::uint64_t every = built.output.every_steps;

  const double dt = world.dt_s;
  // The hopper running low during a pass: a pass that takes more sand than the charge holds
  // spreads the rest of the bed from the pile alone, and nothing else in the result shows it (the
  // layer just reads loose). Looked at every 0.25 ms of a pass (a loop over the bodies, against
  // thousands of steps' contact work); "low" is under 5 % of the charge (or three of the largest
  // grains, for a charge of a few dozen), where the last sand lies on the hopper's walls rather
  // than over its slot. Once per layer, and only while the blade is over the bed (past its end,
  // or after the pass, an empty hopper starves nothing).
  const double hopper_low_fraction = 0.05;
  const std::uint64_t hopper_check_every = std::max<std::uint64_t>(1, std::uint64_t(std::ceil(0.25e-3 / dt)));
  std::size_t hopper_low_reported_layer = SIZE_MAX;  // the layer last warned of
  const Box bed_for_hopper_check = layout.bed_region();
  double next_pour_s = 0;
  std::size_t next_layer = 0;
  bool topped_up_at_start = true;                // the first charge is poured before the first pass
  std::uint64_t step = 0;
  const std::uint64_t total_steps = std::uint64_t(std::ceil(layout.end_time_s / dt));
  std::uint64_t progress_every = std::max<std::uint64_t>(1, total_steps / 200);
  std::ostringstream start;
  start << "recoating: " << p.layers << " layers of " << p.layer_thickness_m * 1e3 << " mm at "
        << p.recoater.speed_m_s * 1e3 << " mm/s, strip " << p.strip_width_m * 1e3 << " x "
        << p.job_box.length_m * 1e3 << " mm, silica mass fraction " << p.sand.silica_mass_fraction << ", "
        << total_steps << " steps of " << dt << " s (" << layout.end_time_s << " s simulated)";
  say(start.str());
  if (writer) writer->write(world, 0);

  while (world.time_s + 0.5 * dt < layout.end_time_s) {
    const double t_next = world.time_s + dt;
    // The first charge, poured in batches until shortly before the first pass.
    if (world.time_s >= next_pour_s && world.time_s < pour_until_s) {
      pour_batch("charge");
      next_pour_s += pour_interval_s;
    }
    if (!first_charge_checked && world.time_s >= pour_until_s) {
      // The charge can still come out short (the check before the run counts full batches): the
      // run goes on with what was poured, and says so.
      first_charge_checked = true;
      result.first_charge_kg = charged_kg;
      const double grain_kg = account_mass(world, layout, charged_kg, charged_bodies).largest_grain_kg;
      if (charged_kg < p.sand.charge_kg - std::max(0.01 * p.sand.charge_kg, grain_kg)) {
        // A batch finds room only where the one before has fallen clear, and none once the
        // hopper is full up to the pouring region: which of the two it was, the run cannot tell.
        const std::string w = "the first charge is " + fmt(charged_kg * 1e6) + " mg of the " +
                              fmt(p.sand.charge_kg * 1e6) + " mg asked (process.sand.charge_mg): the pour could not place more before the first pass at " +
                              fmt(first_pass_s * 1e3) + " ms; lengthen process.timing.settle_before_first_pass_s, or lower the charge if the hopper is full";
        result.warnings.push_back(w);
        say("warning: " + w);
      }
    }
    if (next_layer < layout.layers.size() && t_next >= layout.layers[next_layer].measure_s) {
      const int k = int(next_layer);
      LayerMetrics m = measure_layer(world, measure);
      m.index = k;
      const MassAccount acc = account_mass(world, layout, charged_kg, charged_bodies);
      say("layer " + std::to_string(k) + ": porosity " + fmt(m.porosity) + ", solid " +
          fmt(m.particle_volume_mm3) + " mm3, roughness " + fmt(m.roughness_mm) + " mm, coordination " +
          fmt(m.coordination) + ", silica " + fmt(m.silica_fraction) + "; sand: hopper " +
          fmt(acc.in_hopper_kg * 1e6) + " mg, bed " + fmt(acc.on_bed_kg * 1e6) + " mg, swept " +
          fmt(acc.swept_past_end_kg * 1e6) + " mg, elsewhere " + fmt(acc.elsewhere_kg * 1e6) + " mg");
      if (p.measure.bonds) {
        // Binder bridges and the virtual shear test on a window of the layer at the middle of
        // the measuring region (bond_analysis.hpp), sheared along the recoating direction.
        Box sample = measure.region;
        const double yc = 0.5 * (sample.lo_m.y() + sample.hi_m.y());
        sample.lo_m.y() = std::max(sample.lo_m.y(), yc - 0.5 * p.measure.bond_sample_length_m);
        sample.hi_m.y() = std::min(sample.hi_m.y(), yc + 0.5 * p.measure.bond_sample_length_m);
        // The sample's height is that of the grains in it, so that a sparse layer (grains only
        // near its bottom) still has grains in both grips of the shear test.
        {
          double z_lo = INFINITY, z_hi = -INFINITY;
          const ParticleStore& ps = world.particles;
          for (std::size_t b = 0; b < ps.body_count(); ++b) {
            const Vec3& x = ps.position[b];
            if (is_fixed_body(ps, Index(b)) || (x.array() < sample.lo_m.array()).any() || (x.array() >= sample.hi_m.array()).any())
              continue;
            for (Index e = ps.first_element[b]; e < ps.first_element[b + 1]; ++e) {
              z_lo = std::min(z_lo, ps.element_position[e].z() - ps.element_radius[e]);
              z_hi = std::max(z_hi, ps.element_position[e].z() + ps.element_radius[e]);
            }
          }
          if (z_hi > z_lo) {
            sample.lo_m.z() = std::max(sample.lo_m.z(), z_lo);
            sample.hi_m.z() = std::min(sample.hi_m.z(), z_hi);
          }
        }
        BinderSettings binder;
        binder.layer_thickness_m = p.layer_thickness_m;
        ShearTestSettings shear;
        shear.shear_axis = 1;
        shear.rolling = s.effects.rolling;
        try {
          const BondAnalysis ba = analyse_layer_bonds(world, sample, binder, shear);
          m.bond_shear_force_mN = ba.critical_shear_force_mN;
          m.bonds = int(ba.bonds_formed);
          m.bending_strength_MPa = ba.bending_strength_MPa;
          say("layer " + std::to_string(k) + " bonds: " + std::to_string(ba.bonds_formed) + " bridges among " +
              std::to_string(ba.grains) + " grains, critical shear force " + fmt(ba.critical_shear_force_mN) +
              " mN (" + std::to_string(ba.bonds_broken) + " broken, inertial number " + fmt(ba.inertial_number, 2) +
              ", " + fmt(ba.shear_test_wall_time_s, 3) + " s), bending strength estimate " +
              fmt(ba.bending_strength_MPa) + " MPa");
        } catch (const std::exception& e) {
          m.bond_shear_force_mN = m.bending_strength_MPa = std::nan("");
          say("layer " + std::to_string(k) + " bonds: not analysed: " + e.what());
        }
      }
      result.layers.push_back(m);
      if (k + 1 < p.layers) {
        // The platform drops by one layer with the bed on it (its StepDisplacement acts at this
        // step; the bed moves with it as it does when a platform is lowered slowly).
        const Box bed = layout.bed_region();
        std::vector<Index> on_bed;
        for (std::size_t b = 0; b < world.particles.body_count(); ++b) {
          const Vec3& x = world.particles.position[b];
          if (x.y() >= bed.lo_m.y() && x.y() <= bed.hi_m.y() && x.z() < bed.hi_m.z()) on_bed.push_back(Index(b));
        }
        engine.translate_bodies(on_bed, Vec3(0, 0, -p.layer_thickness_m));
        pour_batch("top-up");
        topped_up_at_start = false;
      }
      ++next_layer;
    }
    // A second top-up batch when the recoater is back at its start, at rest.
    if (!topped_up_at_start && next_layer >= 1 && next_layer < layout.layers.size() &&
        world.time_s >= layout.layers[next_layer - 1].return_end_s) {
      pour_batch("top-up");
      topped_up_at_start = true;
    }
    if (next_layer < layout.layers.size() && hopper_low_reported_layer != next_layer && step % hopper_check_every == 0 &&
        world.time_s >= layout.layers[next_layer].pass_start_s && world.time_s <= layout.layers[next_layer].pass_end_s) {
      const double front_m = blade_front_y_m(layout, world.time_s);
      if (front_m <= bed_for_hopper_check.hi_m.y()) {
        const MassAccount acc = account_mass(world, layout, charged_kg, charged_bodies);
        if (acc.in_hopper_kg < std::max(hopper_low_fraction * p.sand.charge_kg, 3 * acc.largest_grain_kg)) {
          const std::string w = "layer " + std::to_string(next_layer) + ": the hopper ran low during the pass (" +
                                fmt(acc.in_hopper_kg * 1e6) + " mg left, under " + fmt(100 * hopper_low_fraction) +
                                " % of the " + fmt(p.sand.charge_kg * 1e6) +
                                " mg charge or three grains, process.sand.charge_mg) at " + fmt(world.time_s * 1e3) +
                                " ms, the blade's front " + fmt((front_m - bed_for_hopper_check.lo_m.y()) * 1e3) +
                                " mm along the " + fmt(p.job_box.length_m * 1e3) +
                                " mm box: the bed beyond may be spread short of sand; raise process.sand.charge_mg";
          result.warnings.push_back(w);
          say("warning: " + w);
          hopper_low_reported_layer = next_layer;
        }
      }
    }
    engine.step();
    ++step;
    result.peak_bodies = std::max(result.peak_bodies, world.particles.body_count());
    if (writer && every > 0 && step % every == 0) writer->write(world, step);
    if (options.progress && step % progress_every == 0) options.progress(world.time_s / layout.end_time_s);
  }
  if (writer) {
    writer->write(world, step);
    writer->finish();
  }
  result.mass = account_mass(world, layout, charged_kg, charged_bodies);
  result.steps = step;
  result.neighbour_builds = engine.neighbour_builds();
  result.simulated_time_s = world.time_s;
  result.time_step_s = dt;
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  say("sand: charged " + fmt(charged_kg * 1e6) + " mg in " + std::to_string(charged_bodies) + " grains; hopper " +
      fmt(result.mass.in_hopper_kg * 1e6) + " mg, bed " + fmt(result.mass.on_bed_kg * 1e6) + " mg, swept past the end " +
      fmt(result.mass.swept_past_end_kg * 1e6) + " mg, elsewhere " + fmt(result.mass.elsewhere_kg * 1e6) +
      " mg; balance error " + fmt(mass_balance_error_kg(result.mass) * 1e6) + " mg");
  if (options.progress) options.progress(1.0);
  return result;
}

}  // namespace recoat::sim
