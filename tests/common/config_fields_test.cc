// Tests for common/config_fields: one list of fields drives the YAML reader and the
// JSON writer.
#include "common/config_fields.h"

#include <gtest/gtest.h>

namespace singulate {
namespace {

enum class Shade { kLight, kDark, kGrey };
constexpr std::array<std::pair<Shade, const char*>, 3> enumNames(Shade) {
  return {{{Shade::kLight, "light"}, {Shade::kDark, "dark"}, {Shade::kGrey, "grey"}}};
}

struct Inner {
  int count = 2;
  std::vector<double> weights = {0.5};
  template <class Fields>
  void visitFields(Fields& f) {
    f("count", count);
    f("weights", weights);
  }
};

struct Outer {
  double length_m = 0.25;
  bool on = true;
  std::string name = "box";
  Eigen::Vector3d corner_B{1.0, 2.0, 3.0};
  Shade shade = Shade::kDark;
  std::map<std::string, double> joints = {{"a", 1.0}, {"b", 2.0}};
  Inner inner;
  Inner spare;  // listed inside a group with a field of its own
  double extra = 7.0;
  template <class Fields>
  void visitFields(Fields& f) {
    f("length_m", length_m);
    f("on", on);
    f("name", name);
    f("corner_B", corner_B);
    f("shade", shade);
    f("joints", joints);
    f("inner", inner);
    f.group("more", [this](auto& g) {
      g("spare", spare);
      g("extra", extra);
    });
  }
};

Outer read(const std::string& text, Problems* problems) {
  Outer o;
  YamlFields fields(parseYaml(text, "demo.yaml"), "demo.yaml", "demo", problems);
  readConfig(fields, &o);
  fields.finish();
  return o;
}

TEST(ConfigFields, TheJsonListsEveryFieldInVisitOrderNestedLikeTheYaml) {
  const nlohmann::ordered_json j = configToJson(Outer{});
  EXPECT_EQ(j.dump(), R"({"length_m":0.25,"on":true,"name":"box","corner_B":[1.0,2.0,3.0],"shade":"dark",)"
                      R"("joints":{"a":1.0,"b":2.0},"inner":{"count":2,"weights":[0.5]},)"
                      R"("more":{"spare":{"count":2,"weights":[0.5]},"extra":7.0}})");
}

TEST(ConfigFields, YamlReadsEveryKindOfFieldAndMissingKeysKeepTheirValues) {
  Problems p;
  const Outer o = read(
      "{length_m: 0.5, name: cube, corner_B: [0, 0, 1], shade: grey, joints: {b: -1.5}, inner: {count: 9},"
      " more: {spare: {weights: [1, 2]}, extra: 3}}",
      &p);
  EXPECT_TRUE(p.empty()) << p.list().front().str();
  EXPECT_EQ(o.length_m, 0.5);
  EXPECT_TRUE(o.on);
  EXPECT_EQ(o.name, "cube");
  EXPECT_EQ(o.corner_B, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(o.shade, Shade::kGrey);
  EXPECT_EQ(o.joints.at("a"), 1.0);  // a name not given keeps its value
  EXPECT_EQ(o.joints.at("b"), -1.5);
  EXPECT_EQ(o.inner.count, 9);
  EXPECT_EQ(o.inner.weights, std::vector<double>{0.5});
  EXPECT_EQ(o.spare.weights, (std::vector<double>{1, 2}));
  EXPECT_EQ(o.extra, 3.0);
}

TEST(ConfigFields, TheJsonReadsBackAsYamlToTheSameConfig) {
  Outer changed;
  changed.length_m = 0.125;
  changed.shade = Shade::kLight;
  changed.joints["c"] = 4.0;
  changed.spare.count = 5;
  Problems p;
  const Outer back = read(configToJson(changed).dump(), &p);
  EXPECT_TRUE(p.empty()) << p.list().front().str();
  EXPECT_EQ(configToJson(back), configToJson(changed));
}

TEST(ConfigFields, ProblemsNameTheNestedFieldAndTheValue) {
  Problems p;
  const Outer o =
      read("{shade: blue, inner: {count: many, cout: 3}, more: {spare: {wieghts: [1]}}, joints: {a: x}}", &p);
  ASSERT_EQ(p.list().size(), 5u);
  std::vector<std::string> fields;
  for (const Problem& problem : p.list()) fields.push_back(problem.field);
  EXPECT_EQ(fields, (std::vector<std::string>{"demo.shade", "demo.joints.a", "demo.inner.count", "demo.inner.cout",
                                              "demo.more.spare.wieghts"}));
  EXPECT_EQ(p.list()[0].message, "expected 'light', 'dark' or 'grey', got 'blue'");
  EXPECT_EQ(p.list()[0].file, "demo.yaml");
  EXPECT_EQ(o.shade, Shade::kDark);  // a bad value leaves the field as it was
  EXPECT_EQ(o.inner.count, 2);
}

TEST(ConfigFields, EnumNamesAreLookedUpByValue) {
  EXPECT_EQ(enumName(Shade::kGrey), "grey");
  EXPECT_EQ(enumName(static_cast<Shade>(17)), "");
}

}  // namespace
}  // namespace singulate
