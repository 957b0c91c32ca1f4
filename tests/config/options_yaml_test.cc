// The generic options machinery on a struct of its own (no library's options): reading a
// whole document or one section of it, --set overrides, errors that name source and key,
// writing and reading back, and OptionsKey telling equal options from different ones.
#include "common/config/options_yaml.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/config/config_fields.h"
#include "common/config/options_key.h"

namespace dronerl {
namespace {

struct Inner {
  double width_m = 1.5;
  std::string name = "a";

  template <class V>
  void Visit(V& v) {
    v.Field("width_m", width_m, Positive());
    v.Field("name", name);
  }
};

struct Outer {
  int count = 3;
  bool on = true;
  uint64_t seed = 7;
  std::vector<double> point = {1.0, 2.0, 3.0};
  Inner inner;
  std::vector<Inner> list = {Inner{}};

  template <class V>
  void Visit(V& v) {
    v.Field("count", count, Positive());
    v.Field("on", on);
    v.Field("seed", seed);
    v.Field("point", point, Vector3());
    v.Section("inner", inner);
    v.List("list", list);
  }
  void Validate() const {
    // Like every Validate(), it names the key in full: it knows where its section sits.
    if (count > 100) throw ConfigError("mine.count", ToConfigString(count), "must be <= 100");
  }
};

struct Document {
  Outer mine;
  Inner other;

  template <class V>
  void Visit(V& v) {
    v.Section("mine", mine);
    v.Section("other", other);
  }
};

std::string Message(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    ReadOptions<Document>(ParseYamlText(yaml, "t.yaml"), "t.yaml", overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(OptionsYamlTest, ReadsFieldsSectionsListsAndOverrides) {
  const Document d = ReadOptions<Document>(
      ParseYamlText("mine:\n  count: 5\n  inner: {name: b}\n  list: [{width_m: 2}, {}]\n", "t"),
      "t", {"mine.point=[0, 0, 1]", "other.width_m=4"});
  EXPECT_EQ(d.mine.count, 5);
  EXPECT_EQ(d.mine.inner.name, "b");
  ASSERT_EQ(d.mine.list.size(), 2u);
  EXPECT_EQ(d.mine.list[0].width_m, 2.0);
  EXPECT_EQ(d.mine.list[1].width_m, 1.5);
  EXPECT_EQ(d.mine.point, (std::vector<double>{0, 0, 1}));
  EXPECT_EQ(d.other.width_m, 4.0);
}

TEST(OptionsYamlTest, ErrorsNameSourceKeyAndProblem) {
  EXPECT_EQ(Message("mine:\n  cuont: 5\n"), "t.yaml: mine.cuont = 5: unknown key");
  EXPECT_EQ(Message("mine:\n  count: x\n"), "t.yaml: mine.count = x: must be an integer");
  EXPECT_EQ(Message("mine:\n  count: -1\n"), "t.yaml: mine.count = -1: must be > 0");
  EXPECT_EQ(Message("mine:\n  count: 101\n"), "t.yaml: mine.count = 101: must be <= 100");
  EXPECT_EQ(Message("", {"mine.inner.width_m=0"}),
            "t.yaml (with --set): mine.inner.width_m = 0: must be > 0");
  EXPECT_EQ(Message("", {"nokey"}), "t.yaml: --set nokey: expected key=value, e.g. a2c.gamma=0.99");
  EXPECT_EQ(Message("spare: 1\n"), "t.yaml: spare = 1: unknown key");
}

TEST(OptionsYamlTest, ASectionIsReadAloneAndOtherSectionsAreNotItsBusiness) {
  const std::string text = "mine:\n  count: 9\nsomeone_else: {anything: [1, 2]}\n";
  EXPECT_EQ(ParseOptionsSection<Outer>(text, "mine", "t").count, 9);
  EXPECT_EQ(ParseOptionsSection<Outer>(text, "mine", "t", {"mine.count=4"}).count, 4);
  EXPECT_EQ(ParseOptionsSection<Outer>("", "mine", "t").count, 3);
  EXPECT_THROW(ParseOptionsSection<Outer>("mine: {count: 0}\n", "mine", "t"), ConfigError);
  EXPECT_THROW(ParseOptionsSection<Outer>("mine: [1\n", "mine", "t"), ConfigError);

  const auto path = std::filesystem::temp_directory_path() / "options_yaml_test.yaml";
  std::ofstream(path) << text;
  EXPECT_EQ(LoadOptionsSection<Outer>(path.string(), "mine").count, 9);
  std::filesystem::remove(path);
  try {
    LoadOptionsSection<Outer>(path.string(), "mine");
    ADD_FAILURE() << "a missing file must throw";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ": cannot open config file");
  }
}

TEST(OptionsYamlTest, WrittenTextReadsBackToTheSameBits) {
  Document d;
  d.mine.point = {0.1, 1.0 / 3.0, -2.5e-17};
  d.mine.seed = 18446744073709551615ull;
  d.mine.list = {Inner{0.7, "x y"}, Inner{}};
  const std::string text = OptionsToYaml(d);
  const Document back = ReadOptions<Document>(ParseYamlText(text, "t"), "t");
  EXPECT_EQ(OptionsToYaml(back), text);
  EXPECT_EQ(back.mine.point, d.mine.point);
  EXPECT_EQ(back.mine.seed, d.mine.seed);
  EXPECT_EQ(OptionsKey(back), OptionsKey(d));
}

TEST(OptionsKeyTest, EqualOptionsShareAKeyAndAnyFieldChangesIt) {
  const Outer base;
  EXPECT_EQ(OptionsKey(base), OptionsKey(Outer{}));
  auto differs = [&](auto change) {
    Outer o;
    change(o);
    return OptionsKey(o) != OptionsKey(base);
  };
  EXPECT_TRUE(differs([](Outer& o) { o.count = 4; }));
  EXPECT_TRUE(differs([](Outer& o) { o.on = false; }));
  EXPECT_TRUE(differs([](Outer& o) { o.seed = 8; }));
  EXPECT_TRUE(differs([](Outer& o) { o.point[2] = std::nextafter(3.0, 4.0); }));  // last bit
  EXPECT_TRUE(differs([](Outer& o) { o.point.push_back(0); }));
  EXPECT_TRUE(differs([](Outer& o) { o.inner.name = "a;"; }));
  EXPECT_TRUE(differs([](Outer& o) { o.list.push_back(Inner{}); }));
  EXPECT_TRUE(differs([](Outer& o) { o.list[0].width_m = 1.25; }));
  // A string cannot imitate the fields after it.
  Outer a, b;
  a.inner.name = "a;";
  b.inner.name = "a";
  EXPECT_NE(OptionsKey(a), OptionsKey(b));
}

}  // namespace
}  // namespace dronerl
