#pragma once
// Required members of the JSON the batch tools read (manifests, results lines), with the
// file and the dotted field in errors.

#include <nlohmann/json.hpp>
#include <string>

#include "common/error.h"

namespace singulate::metrics {

/// object[key]; InputError(file, field, "missing") when there is none.
inline const nlohmann::json& member(const nlohmann::json& object, const std::string& key, const std::string& file,
                                    const std::string& field) {
  if (!object.is_object() || !object.contains(key)) throw InputError(file, field, "missing");
  return object.at(key);
}

/// An integer member; InputError naming the field when it is missing or not an integer.
inline int intMember(const nlohmann::json& object, const std::string& key, const std::string& file,
                     const std::string& field) {
  const nlohmann::json& v = member(object, key, file, field);
  if (!v.is_number_integer()) throw InputError(file, field, "must be an integer, got " + v.dump());
  return v.get<int>();
}

/// A number member; InputError naming the field when it is missing or not a number.
inline double numberMember(const nlohmann::json& object, const std::string& key, const std::string& file,
                           const std::string& field) {
  const nlohmann::json& v = member(object, key, file, field);
  if (!v.is_number()) throw InputError(file, field, "must be a number, got " + v.dump());
  return v.get<double>();
}

}  // namespace singulate::metrics
