#include "common/yaml_fields.h"

#include <gtest/gtest.h>

namespace singulate {
namespace {

struct Demo {
  double a = 1.5;
  int n = 3;
  bool flag = false;
  std::string name = "x";
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
};

Demo load(const std::string& text, Problems* p) {
  Demo d;
  YamlFields y(parseYaml(text, "demo.yaml"), "demo.yaml", "demo", p);
  y.read("a", &d.a);
  y.read("n", &d.n);
  y.read("flag", &d.flag);
  y.read("name", &d.name);
  y.read("v", &d.v);
  y.finish();
  return d;
}

TEST(YamlFields, MissingKeysKeepDefaults) {
  Problems p;
  const Demo d = load("n: 7", &p);
  EXPECT_TRUE(p.empty());
  EXPECT_EQ(d.n, 7);
  EXPECT_EQ(d.a, 1.5);
  EXPECT_EQ(d.name, "x");
}

TEST(YamlFields, ReadsEveryType) {
  Problems p;
  const Demo d = load("{a: -2.25, n: 4, flag: true, name: hi, v: [1, 2, 3]}", &p);
  EXPECT_TRUE(p.empty());
  EXPECT_EQ(d.a, -2.25);
  EXPECT_TRUE(d.flag);
  EXPECT_EQ(d.name, "hi");
  EXPECT_EQ(d.v, Eigen::Vector3d(1, 2, 3));
}

TEST(YamlFields, UnknownKeysAndWrongTypesAreNamedProblems) {
  Problems p;
  load("{a: abc, n: 2.5, v: [1, 2], colour: red}", &p);
  ASSERT_EQ(p.list().size(), 4u);
  EXPECT_EQ(p.list()[0].field, "demo.a");
  EXPECT_NE(p.list()[0].message.find("'abc'"), std::string::npos);
  EXPECT_EQ(p.list()[1].field, "demo.n");
  EXPECT_EQ(p.list()[2].field, "demo.v");
  EXPECT_EQ(p.list()[3].field, "demo.colour");
  EXPECT_EQ(p.list()[3].message, "unknown key");
}

TEST(YamlFields, NonFiniteNumbersAreRejected) {
  Problems p;
  load("a: .nan", &p);
  ASSERT_EQ(p.list().size(), 1u);
  EXPECT_EQ(p.list()[0].field, "demo.a");
}

TEST(ParseYaml, MalformedTextNamesSourceAndLine) {
  try {
    parseYaml("a: [1, 2\nb: 3", "bad.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("line"), std::string::npos);
  }
}

std::string parseError(const std::string& text) {
  try {
    parseYaml(text, "dup.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ParseYaml, ADuplicateKeyIsRefusedWithItsPathAndLines) {
  EXPECT_EQ(parseError("a: 1\nb: 2\na: 3\n"), "dup.yaml: a: duplicate key (line 3; first at line 1)");
  EXPECT_EQ(parseError("pile: {spread: 0.1, spread: 0.2}\n"),
            "dup.yaml: pile.spread: duplicate key (line 1; first at line 1)");
  EXPECT_EQ(parseError("items:\n  - {type: a}\n  - {type: b, type: c}\n"),
            "dup.yaml: items[1].type: duplicate key (line 3; first at line 3)");
  // The same key in two different maps is fine.
  EXPECT_EQ(parseError("a: {x: 1}\nb: {x: 2}\n"), "");
}

TEST(ParseYaml, DeepNestingIsRefusedNotRecursedInto) {
  EXPECT_EQ(parseError(std::string(60, '[') + std::string(60, ']')), "");
  EXPECT_NE(parseError(std::string(100, '[') + std::string(100, ']')).find("nested more than 64 levels"),
            std::string::npos);
}

TEST(ParseYaml, AListOrMapAsAKeyIsRefused) {
  EXPECT_NE(parseError("? [a, b]\n: 3\n").find("a key must be a plain name"), std::string::npos);
}

TEST(LoadYamlFile, MissingFileIsAnInputError) {
  EXPECT_THROW(loadYamlFile("/nonexistent/x.yaml"), InputError);
}

}  // namespace
}  // namespace singulate
