#include "tools/recoat/sweep_results.hpp"
#include "tools/recoat/json_fields.hpp"

#include "sim/output/csv.hpp"
#include "sim/output/output_file.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace recoat::cli {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double layer_quantity(const sim::LayerMetrics& m, std::size_t q) {
  switch (q) {
    case 0: return m.porosity;
    case 1: return m.particle_volume_mm3;
    case 2: return m.bond_shear_force_mN;
    case 3: return double(m.bonds);
    case 4: return m.bending_strength_MPa;
    case 5: return m.roughness_mm;
    case 6: return m.coordination;
    case 7: return m.silica_fraction;
    case 8: return m.segregation_index;
  }
  throw std::logic_error("layer_quantity: no quantity " + std::to_string(q));
}

std::string field(double v) { return std::isfinite(v) ? sim::csv_number(v) : std::string(); }

std::string value_text(const SweepPlan& plan, const SweepPoint& point, std::size_t a) {
  return plan.axes[a].values[point.value_index[a]];
}

}  // namespace

nlohmann::json layer_json(const sim::LayerMetrics& m) {
  return {{"index", m.index},
          {"porosity", m.porosity},
          {"particle_volume_mm3", m.particle_volume_mm3},
          {"region_volume_mm3", m.region_volume_mm3},
          {"porosity_profile", m.porosity_profile},
          {"profile_y_mm", m.profile_y_mm},
          {"roughness_mm", m.roughness_mm},
          {"mean_top_height_mm", m.mean_top_height_mm},
          {"coordination", m.coordination},
          {"silica_fraction", m.silica_fraction},
          {"silica_fraction_profile", m.silica_fraction_profile},
          {"segregation_index", m.segregation_index},
          {"bond_shear_force_mN", m.bond_shear_force_mN},
          {"bonds", m.bonds},
          {"bending_strength_MPa", m.bending_strength_MPa}};
}

sim::LayerMetrics layer_from_json(const nlohmann::json& j, const std::string& where) {
  sim::LayerMetrics m;
  m.index = get_at<int>(j, "index", where);
  m.porosity = number_at(j, "porosity", where);
  m.particle_volume_mm3 = number_at(j, "particle_volume_mm3", where);
  m.region_volume_mm3 = number_at(j, "region_volume_mm3", where);
  m.porosity_profile = get_at<std::vector<double>>(j, "porosity_profile", where);
  m.profile_y_mm = get_at<std::vector<double>>(j, "profile_y_mm", where);
  m.roughness_mm = number_at(j, "roughness_mm", where);
  m.mean_top_height_mm = number_at(j, "mean_top_height_mm", where);
  m.coordination = number_at(j, "coordination", where);
  m.silica_fraction = number_at(j, "silica_fraction", where);
  m.silica_fraction_profile = get_at<std::vector<double>>(j, "silica_fraction_profile", where);
  m.segregation_index = number_at(j, "segregation_index", where);
  m.bond_shear_force_mN = number_at(j, "bond_shear_force_mN", where);
  m.bonds = get_at<int>(j, "bonds", where);
  m.bending_strength_MPa = number_at(j, "bending_strength_MPa", where);
  return m;
}

RunRecord run_record(const SweepRun& run, const sim::RecoatingResult& result) {
  RunRecord r;
  r.id = run.id;
  r.point = run.point;
  r.seed = run.seed;
  r.layers = result.layers;
  r.mass = result.mass;
  r.steps = result.steps;
  r.simulated_time_s = result.simulated_time_s;
  r.wall_time_s = result.wall_time_s;
  r.time_step_s = result.time_step_s;
  r.peak_bodies = result.peak_bodies;
  r.first_charge_kg = result.first_charge_kg;
  r.log = result.log;
  r.warnings = result.warnings;
  return r;
}

nlohmann::json run_record_json(const RunRecord& r) {
  nlohmann::json layers = nlohmann::json::array();
  for (const auto& m : r.layers) layers.push_back(layer_json(m));
  const auto& a = r.mass;
  return {{"format_version", 1},
          {"run", r.id},
          {"point", r.point},
          {"seed", r.seed},
          {"layers", layers},
          {"mass", {{"charged_kg", a.charged_kg},
                    {"left_hopper_kg", a.left_hopper_kg},
                    {"in_hopper_kg", a.in_hopper_kg},
                    {"on_bed_kg", a.on_bed_kg},
                    {"swept_past_end_kg", a.swept_past_end_kg},
                    {"elsewhere_kg", a.elsewhere_kg},
                    {"largest_grain_kg", a.largest_grain_kg},
                    {"charged_bodies", a.charged_bodies},
                    {"first_charge_kg", r.first_charge_kg}}},
          {"steps", r.steps},
          {"simulated_time_s", r.simulated_time_s},
          {"wall_time_s", r.wall_time_s},
          {"time_step_s", r.time_step_s},
          {"peak_bodies", r.peak_bodies},
          {"log", r.log},
          {"warnings", r.warnings}};
}

RunRecord run_record_from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw std::invalid_argument(where + ": not a JSON object");
  RunRecord r;
  r.id = get_at<std::string>(j, "run", where);
  r.point = get_at<std::size_t>(j, "point", where);
  r.seed = get_at<std::uint64_t>(j, "seed", where);
  const auto layers = get_at<nlohmann::json>(j, "layers", where);
  if (!layers.is_array()) throw std::invalid_argument(where + ": 'layers' is not an array");
  for (std::size_t i = 0; i < layers.size(); ++i)
    r.layers.push_back(layer_from_json(layers[i], where + ": layers[" + std::to_string(i) + "]"));
  const auto mass = get_at<nlohmann::json>(j, "mass", where);
  const std::string mw = where + ": mass";
  r.mass.charged_kg = number_at(mass, "charged_kg", mw);
  r.mass.left_hopper_kg = number_at(mass, "left_hopper_kg", mw);
  r.mass.in_hopper_kg = number_at(mass, "in_hopper_kg", mw);
  r.mass.on_bed_kg = number_at(mass, "on_bed_kg", mw);
  r.mass.swept_past_end_kg = number_at(mass, "swept_past_end_kg", mw);
  r.mass.elsewhere_kg = number_at(mass, "elsewhere_kg", mw);
  r.mass.largest_grain_kg = number_at(mass, "largest_grain_kg", mw);
  r.mass.charged_bodies = get_at<std::uint64_t>(mass, "charged_bodies", mw);
  r.steps = get_at<std::uint64_t>(j, "steps", where);
  r.simulated_time_s = number_at(j, "simulated_time_s", where);
  r.wall_time_s = number_at(j, "wall_time_s", where);
  r.time_step_s = number_at(j, "time_step_s", where);
  r.peak_bodies = get_at<std::size_t>(j, "peak_bodies", where);
  r.log = get_at<std::vector<std::string>>(j, "log", where);
  // Kept since 2026-12-21: a run file from before has neither (and read as none).
  if (mass.contains("first_charge_kg")) r.first_charge_kg = number_at(mass, "first_charge_kg", mw);
  if (j.contains("warnings")) r.warnings = get_at<std::vector<std::string>>(j, "warnings", where);
  return r;
}

void write_run_record(const std::string& path, const RunRecord& record) {
  sim::OutputFile file(path, sim::OutputFile::Mode::replace_atomically);
  file.write(run_record_json(record).dump(1) + "\n");
  file.close();
}

std::optional<RunRecord> read_run_record(const std::string& path, const SweepRun& run, std::string* problem) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  try {
    const auto j = nlohmann::json::parse(in);
    RunRecord r = run_record_from_json(j, path);
    if (r.id != run.id || r.seed != run.seed || r.point != run.point)
      throw std::invalid_argument(path + ": holds run " + r.id + ", expected " + run.id);
    return r;
  } catch (const std::exception& e) {
    if (problem) *problem = e.what();
    return std::nullopt;
  }
}

std::string LayerSelection::text() const {
  if (all()) return "all";
  if (first == last) return std::to_string(first);
  return std::to_string(first) + "-" + std::to_string(last);
}

LayerSelection parse_layer_selection(const std::string& text) {
  if (text == "all") return {};
  const auto bad = [&] {
    return std::invalid_argument("--layers " + text + ": expected all, K or K-M (layer indices from 0, K <= M)");
  };
  const auto dash = text.find('-');
  const auto parse = [&](const std::string& s) {
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 6) throw bad();
    return std::stoi(s);
  };
  LayerSelection sel;
  sel.first = parse(text.substr(0, dash));
  sel.last = dash == std::string::npos ? sel.first : parse(text.substr(dash + 1));
  if (sel.last < sel.first) throw bad();
  return sel;
}

const std::vector<SweepQuantity>& sweep_quantities() {
  static const std::vector<SweepQuantity> q = {
      {"porosity", "layer porosity over the measuring region, fraction"},
      {"particle_volume_mm3", "solid volume inside the measuring region, mm^3"},
      {"bond_shear_force_mN", "critical shear force carried by the binder bridges, mN"},
      {"bonds", "binder bridges formed in the shear sample"},
      {"bending_strength_MPa", "estimated bending strength, MPa"},
      {"roughness_mm", "RMS roughness of the layer top, mm"},
      {"coordination", "mean contacts per body in the region"},
      {"silica_fraction", "silica mass fraction of the solid in the region"},
      {"segregation_index", "RMS relative deviation of the silica fraction per cell from the nominal"},
  };
  return q;
}

std::vector<double> run_values(const RunRecord& record, const LayerSelection& layers) {
  std::vector<double> sums(sweep_quantities().size(), 0.0);
  int count = 0;
  for (const auto& m : record.layers) {
    if (!layers.all() && (m.index < layers.first || m.index > layers.last)) continue;
    for (std::size_t q = 0; q < sums.size(); ++q) sums[q] += layer_quantity(m, q);
    ++count;
  }
  if (count == 0) {
    std::string have = record.layers.empty() ? "none" : std::to_string(record.layers.front().index) + "-" +
                                                            std::to_string(record.layers.back().index);
    throw std::invalid_argument("run " + record.id + " has no measured layer in --layers " + layers.text() +
                                " (it has " + have + ")");
  }
  for (double& s : sums) s /= count;
  return sums;
}

std::vector<PointSummary> summarise_sweep(const SweepPlan& plan, const std::vector<std::optional<RunRecord>>& records,
                                          const std::vector<FailedRun>& failed, const LayerSelection& layers,
                                          const sim::GrubbsSettings& grubbs) {
  if (records.size() != plan.runs.size())
    throw std::invalid_argument("summarise_sweep: " + std::to_string(records.size()) + " records for " +
                                std::to_string(plan.runs.size()) + " runs");
  const std::size_t nq = sweep_quantities().size();
  std::vector<PointSummary> points(plan.points.size());
  for (std::size_t p = 0; p < points.size(); ++p) {
    points[p].point = p;
    points[p].quantities.resize(nq);
  }
  for (const auto& f : failed) points.at(plan.runs.at(f.run).point).failed.push_back(f);
  for (std::size_t r = 0; r < plan.runs.size(); ++r) {
    if (!records[r]) continue;
    const SweepRun& run = plan.runs[r];
    PointSummary& ps = points[run.point];
    ps.finished_seeds.push_back(run.seed);
    ps.wall_time_s += records[r]->wall_time_s;
    const std::vector<double> v = run_values(*records[r], layers);
    for (std::size_t q = 0; q < nq; ++q) {
      if (!std::isfinite(v[q])) continue;  // a quantity the run did not measure
      ps.quantities[q].seeds.push_back(run.seed);
      ps.quantities[q].values.push_back(v[q]);
    }
  }
  for (auto& ps : points) {
    for (auto& qs : ps.quantities) {
      qs.mean = qs.sd = kNaN;
      if (qs.values.empty()) continue;
      qs.screen = sim::grubbs_screen(qs.values, grubbs);
      qs.kept = qs.screen.kept.size();
      qs.mean = qs.screen.mean;
      qs.sd = qs.kept > 1 ? qs.screen.standard_deviation : kNaN;
      for (std::size_t i : qs.screen.removed) qs.outlier_seeds.push_back(qs.seeds[i]);
    }
  }
  return points;
}

nlohmann::json point_values_json(const SweepPlan& plan, const SweepPoint& point) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t a = 0; a < plan.axes.size(); ++a) {
    const std::string& text = value_text(plan, point, a);
    const auto number = numeric_value(text);
    if (number) j[plan.axes[a].column] = *number;
    else j[plan.axes[a].column] = text;
  }
  return j;
}

nlohmann::json sweep_json(const SweepPlan& plan, const std::vector<PointSummary>& points,
                          const std::vector<std::optional<RunRecord>>& records, const LayerSelection& layers,
                          const sim::GrubbsSettings& grubbs) {
  const auto& quantities = sweep_quantities();
  nlohmann::json swept = nlohmann::json::array();
  for (const auto& a : plan.axes) {
    nlohmann::json values = nlohmann::json::array();
    for (const auto& v : a.values) {
      const auto n = numeric_value(v);
      if (n) values.push_back(*n);
      else values.push_back(v);
    }
    swept.push_back({{"key", a.key}, {"column", a.column}, {"values", values}, {"labels", a.labels}});
  }
  nlohmann::json out_points = nlohmann::json::array();
  nlohmann::json failed_runs = nlohmann::json::array();
  for (const auto& ps : points) {
    const SweepPoint& point = plan.points[ps.point];
    nlohmann::json j = point_values_json(plan, point);
    j["point"] = point.id;
    j["label"] = point.label;
    j["planned_seeds"] = plan.seeds;
    j["seeds"] = ps.finished_seeds.size();
    j["kept_seeds"] = ps.quantities[0].kept;
    j["seed_list"] = ps.finished_seeds;
    nlohmann::json failed = nlohmann::json::array();
    for (const auto& f : ps.failed) {
      const SweepRun& run = plan.runs[f.run];
      failed.push_back({{"seed", run.seed}, {"reason", f.reason}});
      failed_runs.push_back({{"run", run.id}, {"point", point.id}, {"label", point.label},
                             {"seed", run.seed}, {"reason", f.reason}});
    }
    j["failed_seeds"] = failed;
    for (std::size_t q = 0; q < quantities.size(); ++q) {
      const QuantitySummary& qs = ps.quantities[q];
      const std::string& name = quantities[q].name;
      j[name + "_mean"] = qs.mean;
      j[name + "_sd"] = qs.sd;
      j[name + "_kept_seeds"] = qs.kept;
      j[name + "_values"] = qs.values;
      nlohmann::json outliers = nlohmann::json::array();
      for (std::size_t k = 0; k < qs.screen.removed.size(); ++k) {
        const std::size_t i = qs.screen.removed[k];
        const auto& test = qs.screen.tests.at(k);
        outliers.push_back({{"seed", qs.seeds[i]}, {"value", qs.values[i]}, {"G", test.statistic},
                            {"G_critical", test.critical_value}, {"n", test.n}});
      }
      j[name + "_outliers"] = outliers;
    }
    j["wall_s"] = ps.wall_time_s;
    out_points.push_back(j);
  }
  nlohmann::json runs = nlohmann::json::array();
  for (std::size_t r = 0; r < plan.runs.size(); ++r) {
    const SweepRun& run = plan.runs[r];
    nlohmann::json j = {{"run", run.id}, {"point", plan.points[run.point].id}, {"seed", run.seed}};
    if (!records[r]) {
      j["status"] = "not done";
      for (const auto& ps : points)
        for (const auto& f : ps.failed)
          if (f.run == r) j["status"] = "failed";
    } else {
      j["status"] = "done";
      const std::vector<double> v = run_values(*records[r], layers);
      for (std::size_t q = 0; q < quantities.size(); ++q) j[quantities[q].name] = v[q];
      j["layers"] = records[r]->layers.size();
      j["wall_s"] = records[r]->wall_time_s;
      j["steps"] = records[r]->steps;
      j["simulated_time_s"] = records[r]->simulated_time_s;
    }
    runs.push_back(j);
  }
  return {{"format_version", 1},
          {"scene", plan.scene_origin},
          {"overrides", plan.common_overrides},
          {"swept", swept},
          {"seeds", plan.seeds},
          {"base_seed", plan.base_seed},
          {"layers", layers.text()},
          {"grubbs", {{"alpha", grubbs.alpha},
                      {"sides", grubbs.sides == sim::GrubbsSides::one_sided ? "one" : "two"},
                      {"iterate", grubbs.iterate}}},
          {"points", out_points},
          {"runs", runs},
          {"failed_runs", failed_runs}};
}

void write_sweep_tables(const std::string& sweep_csv, const std::string& runs_csv, const SweepPlan& plan,
                        const std::vector<PointSummary>& points,
                        const std::vector<std::optional<RunRecord>>& records, const LayerSelection& layers) {
  const auto& quantities = sweep_quantities();
  sim::CsvRow header = {"point"};
  for (const auto& a : plan.axes) header.push_back(a.column);
  sim::CsvRow runs_header = header;
  header.insert(header.end(), {"seeds", "kept_seeds"});
  for (const auto& q : quantities) header.insert(header.end(), {q.name + "_mean", q.name + "_sd", q.name + "_kept"});
  header.push_back("wall_s");
  std::vector<sim::CsvRow> rows;
  for (const auto& ps : points) {
    const SweepPoint& point = plan.points[ps.point];
    sim::CsvRow row = {point.id};
    for (std::size_t a = 0; a < plan.axes.size(); ++a) row.push_back(value_text(plan, point, a));
    row.push_back(std::to_string(ps.finished_seeds.size()));
    row.push_back(std::to_string(ps.quantities[0].kept));
    for (const auto& qs : ps.quantities) {
      row.push_back(field(qs.mean));
      row.push_back(field(qs.sd));
      row.push_back(std::to_string(qs.kept));
    }
    row.push_back(field(ps.wall_time_s));
    rows.push_back(row);
  }
  sim::write_csv(sweep_csv, header, rows);

  runs_header.insert(runs_header.begin(), "run");
  runs_header.insert(runs_header.end(), {"seed", "status"});
  for (const auto& q : quantities) runs_header.push_back(q.name);
  runs_header.insert(runs_header.end(), {"layers", "wall_s"});
  std::vector<sim::CsvRow> run_rows;
  for (std::size_t r = 0; r < plan.runs.size(); ++r) {
    const SweepRun& run = plan.runs[r];
    const SweepPoint& point = plan.points[run.point];
    sim::CsvRow row = {run.id, point.id};
    for (std::size_t a = 0; a < plan.axes.size(); ++a) row.push_back(value_text(plan, point, a));
    row.push_back(std::to_string(run.seed));
    if (records[r]) {
      row.push_back("done");
      for (double v : run_values(*records[r], layers)) row.push_back(field(v));
      row.push_back(std::to_string(records[r]->layers.size()));
      row.push_back(field(records[r]->wall_time_s));
    } else {
      bool failed = false;
      for (const auto& f : points[run.point].failed) failed = failed || f.run == r;
      row.push_back(failed ? "failed" : "missing");
      row.insert(row.end(), quantities.size() + 2, "");
    }
    run_rows.push_back(row);
  }
  sim::write_csv(runs_csv, runs_header, run_rows);
}

}  // namespace recoat::cli
