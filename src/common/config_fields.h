#pragma once
// Config structs list their fields once, in a `visitFields` member, and every reader and
// writer walks that list:
//
//   struct CameraIntrinsics {
//     double fx = 525.0;
//     Eigen::Vector3d light_B{0, 0, 1};
//     SeenPointsConfig seen_points;  // a nested config (it has its own visitFields)
//     template <class Fields> void visitFields(Fields& f) {
//       f("fx", fx);
//       f("light_B", light_B);
//       f("seen_points", seen_points);
//     }
//   };
//
//   readConfig(yaml_fields, &camera);         // strict YAML: unknown keys and bad types are Problems
//   nlohmann::ordered_json j = configToJson(camera);  // every field, in visitFields order
//
// A field's key is the YAML key and the JSON key; a nested config is a nested map. An
// enum field names its values through `enumNames(E)`, found by argument-dependent
// lookup, returning {value, name} pairs. `f.group(key, fn)` makes a nested map of fields
// that belong to different structs (fn(sub) lists them on `sub`).
// Validation (ranges, cross-field rules) stays in each config's validate(): it is logic,
// not a list of fields.

#include <Eigen/Core>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <utility>

#include "common/yaml_fields.h"

namespace singulate {
namespace config_fields_detail {
struct Probe {
  template <class T>
  void operator()(const char*, T&) {}
  template <class F>
  void group(const char*, F&&) {}
};
template <class T>
struct IsEigenVector : std::false_type {};
template <int N>
struct IsEigenVector<Eigen::Matrix<double, N, 1>> : std::true_type {};
}  // namespace config_fields_detail

/// A struct with `template <class Fields> void visitFields(Fields&)`.
template <class T>
concept VisitableConfig = requires(T& t, config_fields_detail::Probe& f) {
  t.visitFields(f);
};

/// An enum whose values have names: `enumNames(E{})` returns a range of {value, name} pairs.
template <class E>
concept NamedEnum = std::is_enum_v<E> && requires(E e) {
  enumNames(e);
};

/// The name of an enum value ("" for a value without one).
template <NamedEnum E>
std::string enumName(E value) {
  for (const auto& [v, name] : enumNames(value)) {
    if (v == value) return name;
  }
  return "";
}

/// Reads the fields a config lists from a YAML map (YamlFields's rules: a missing key
/// keeps the value, a wrong type is a problem naming the dotted path). Nested configs
/// and groups are nested maps whose unknown keys are reported; the caller reports this
/// map's own with fields.finish().
class YamlConfigReader {
 public:
  explicit YamlConfigReader(YamlFields& fields) : fields_(fields) {}

  template <class T>
  void operator()(const char* key, T& value) {
    if constexpr (VisitableConfig<T>) {
      group(key, [&value](YamlConfigReader& sub) { value.visitFields(sub); });
    } else if constexpr (NamedEnum<T>) {
      std::string name;
      fields_.read(key, &name);
      if (!name.empty()) readEnum(key, name, &value);
    } else {
      fields_.read(key, &value);
    }
  }

  template <class F>
  void group(const char* key, F&& list_fields) {
    YamlFields child = fields_.child(key);
    YamlConfigReader sub(child);
    list_fields(sub);
    child.finish();
  }

 private:
  template <class E>
  void readEnum(const char* key, const std::string& name, E* value) {
    std::string expected;
    const auto& names = enumNames(*value);
    std::size_t i = 0;
    const std::size_t n = std::size(names);
    for (const auto& [v, candidate] : names) {
      if (candidate == name) {
        *value = v;
        return;
      }
      expected += (i == 0 ? "'" : (i + 1 == n ? " or '" : ", '")) + std::string(candidate) + "'";
      ++i;
    }
    fields_.problems()->add(fields_.file(), fields_.fieldPath(key), "expected " + expected + ", got '" + name + "'");
  }

  YamlFields& fields_;
};

/// Writes the fields a config lists into a JSON object, in visitFields order.
class JsonConfigWriter {
 public:
  explicit JsonConfigWriter(nlohmann::ordered_json& out) : out_(out) {}

  template <class T>
  void operator()(const char* key, T& value) {
    if constexpr (VisitableConfig<T>) {
      group(key, [&value](JsonConfigWriter& sub) { value.visitFields(sub); });
    } else if constexpr (NamedEnum<T>) {
      out_[key] = enumName(value);
    } else if constexpr (config_fields_detail::IsEigenVector<T>::value) {
      nlohmann::ordered_json list = nlohmann::ordered_json::array();
      for (int i = 0; i < value.size(); ++i) list.push_back(value[i]);
      out_[key] = std::move(list);
    } else {
      out_[key] = value;
    }
  }

  template <class F>
  void group(const char* key, F&& list_fields) {
    nlohmann::ordered_json sub = nlohmann::ordered_json::object();
    JsonConfigWriter writer(sub);
    list_fields(writer);
    out_[key] = std::move(sub);
  }

 private:
  nlohmann::ordered_json& out_;
};

/// Reads `config`'s fields from `fields` (see YamlConfigReader); does not call finish().
template <VisitableConfig Config>
void readConfig(YamlFields& fields, Config* config) {
  YamlConfigReader reader(fields);
  config->visitFields(reader);
}

/// Reads the nested map `key` of `parent` into `config` and reports its unknown keys.
template <VisitableConfig Config>
void readConfigSection(YamlFields& parent, const std::string& key, Config* config) {
  YamlFields child = parent.child(key);
  readConfig(child, config);
  child.finish();
}

/// Every field of `config`, nested like the YAML, keys in visitFields order.
template <VisitableConfig Config>
nlohmann::ordered_json configToJson(const Config& config) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  JsonConfigWriter writer(out);
  // visitFields only reads through a writer; it is not const because readers share it.
  const_cast<Config&>(config).visitFields(writer);
  return out;
}

}  // namespace singulate
