#include "tools/recoat/sweep_point_porosity.hpp"

#include "sim/analysis/statistics.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace recoat::cli {

PointPorosity point_porosity_all_seeds(const nlohmann::json& point, const std::string& where) {
  PointPorosity out;
  const auto values = point.find("porosity_values");
  if (values != point.end() && !values->is_null()) {
    if (!values->is_array() || values->empty())
      throw std::invalid_argument(where + ": porosity_values: expected a non-empty array of numbers");
    std::vector<double> v;
    for (const auto& x : *values) {
      if (!x.is_number() || !std::isfinite(x.get<double>()))
        throw std::invalid_argument(where + ": porosity_values: expected numbers, got " + x.dump());
      v.push_back(x.get<double>());
    }
    out.mean = sim::mean(v);
    out.sd = v.size() > 1 ? sim::sample_standard_deviation(v) : 0.0;
    out.seeds = int(v.size());
    return out;
  }
  const auto mean = point.find("porosity_mean");
  if (mean == point.end() || !mean->is_number())
    throw std::invalid_argument(where + ": neither porosity_values nor a numeric porosity_mean");
  out.mean = mean->get<double>();
  const auto sd = point.find("porosity_sd");
  out.sd = sd != point.end() && sd->is_number() ? sd->get<double>() : 0.0;
  out.seeds = point.value("kept_seeds", point.value("seeds", 1));
  return out;
}

}  // namespace recoat::cli
