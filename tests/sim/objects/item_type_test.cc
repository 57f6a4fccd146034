#include "sim/objects/item_type.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/error.h"

namespace singulate::sim {
namespace {
namespace fs = std::filesystem;

TEST(ItemLibrary, ShipsAtLeastSixteenTypesInTheTwoToTenCentimetreRange) {
  ItemLibrary& library = ItemLibrary::shipped();
  const auto names = library.names();
  ASSERT_GE(names.size(), 16u);
  int textured = 0, green = 0, toiletry = 0, toy = 0;
  for (const auto& name : names) {
    const ItemType& item = library.get(name);
    EXPECT_GE(item.extents.maxCoeff(), 0.02 - 1e-6) << name;
    EXPECT_LE(item.extents.maxCoeff(), 0.10 + 1e-6) << name;
    EXPECT_GT(item.mass, 0) << name;
    textured += item.hasTag("textured");
    green += item.hasTag("green");
    toiletry += item.hasTag("toiletry");
    toy += item.hasTag("toy");
    if (item.hasTag("textured")) {
      EXPECT_FALSE(item.parts[0].texture.empty()) << name;
    } else {
      EXPECT_TRUE(item.parts[0].texture.empty()) << name;
    }
  }
  EXPECT_GE(green, 2);
  EXPECT_GE(toiletry, 4);
  EXPECT_GE(toy, 3);
  EXPECT_GE(textured, 10);
}

TEST(ItemLibrary, NonConvexItemsUseConvexParts) {
  EXPECT_EQ(ItemLibrary::shipped().get("toy_l").collision, ItemType::Collision::kConvexParts);
  EXPECT_EQ(ItemLibrary::shipped().get("box_checker").collision, ItemType::Collision::kConvexHull);
}

TEST(ItemLibrary, UnknownTypeIsAnInputError) {
  EXPECT_THROW(ItemLibrary::shipped().get("no_such_item"), InputError);
}

class ItemYamlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("singulate_item_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    fs::copy_file(ItemLibrary::shipped().root() / "green_box" / "mesh.obj", dir_ / "mesh.obj",
                  fs::copy_options::overwrite_existing);
    fs::copy_file(ItemLibrary::shipped().root() / "green_box" / "mesh.mtl", dir_ / "mesh.mtl",
                  fs::copy_options::overwrite_existing);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string errorFor(const std::string& yaml) {
    { std::ofstream(dir_ / "item.yaml") << yaml; }
    try {
      loadItemType(dir_ / "item.yaml", "test");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(ItemYamlTest, NegativeMassIsNamed) {
  const std::string e = errorFor("mesh: mesh.obj\nmass: -0.1\n");
  EXPECT_NE(e.find("item.yaml: mass: must be in (0, 10] kg, got -0.1"), std::string::npos) << e;
}

TEST_F(ItemYamlTest, NonFiniteValuesAndUnknownKeysAreNamed) {
  const std::string e = errorFor("mesh: mesh.obj\nfriction: .inf\ncolour: red\n");
  EXPECT_NE(e.find("friction"), std::string::npos) << e;
  EXPECT_NE(e.find("colour: unknown key"), std::string::npos) << e;
}

TEST_F(ItemYamlTest, MissingMeshFileIsNamed) {
  const std::string e = errorFor("mesh: nothing_here.obj\n");
  EXPECT_NE(e.find("nothing_here.obj"), std::string::npos) << e;
}

TEST_F(ItemYamlTest, AMeshThatCollapsesToAPointOrASheetIsRefused) {
  std::ofstream(dir_ / "point.obj") << "v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\n";
  EXPECT_NE(errorFor("mesh: point.obj\n").find("is not a table-top item"), std::string::npos);
  std::ofstream(dir_ / "sheet.obj") << "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nf 1 2 3\n";
  EXPECT_NE(errorFor("mesh: sheet.obj\n").find("every side in [0.002, 0.5] m"), std::string::npos);
}

TEST_F(ItemYamlTest, AValidFileLoads) {
  EXPECT_EQ(errorFor("mesh: mesh.obj\nmass: 0.05\ntags: [green]\n"), "");
}

}  // namespace
}  // namespace singulate::sim
