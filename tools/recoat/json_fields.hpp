// Reading one field of a JSON object that recoat wrote (run records, sweep messages), with an
// error that says where and which key: std::invalid_argument("<where>: missing key 'k'").
#pragma once

#include <nlohmann/json.hpp>

#include <limits>
#include <stdexcept>
#include <string>

namespace recoat::cli {

// A number that JSON may have written as null (non-finite) reads back as NaN.
inline double number_at(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.contains(key)) throw std::invalid_argument(where + ": missing key '" + key + "'");
  const auto& v = j.at(key);
  if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!v.is_number()) throw std::invalid_argument(where + ": '" + key + "' is not a number");
  return v.get<double>();
}

template <class T>
T get_at(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.contains(key)) throw std::invalid_argument(where + ": missing key '" + key + "'");
  try {
    return j.at(key).get<T>();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(where + ": '" + key + "': " + e.what());
  }
}

}  // namespace recoat::cli
