// core::check_keys: unknown and repeated keys of a mapping, with the line and a "did you mean" (issue 22, item 8).
#include "holoplan/core/key_check.hpp"

#include <gtest/gtest.h>

namespace holoplan::core {
namespace {

const std::vector<std::string> kLimits = {"rod_speed", "sprocket_speed", "rod_accel", "sprocket_accel",
                                          "slip_speed", "rod_jerk", "sprocket_jerk"};

TEST(KeyCheck, EditDistanceIsLevenshtein) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("colour", "color"), 1u);
  EXPECT_EQ(edit_distance("rod_jerks", "rod_jerk"), 1u);
  EXPECT_EQ(edit_distance("flaw", "lawn"), 2u);
}

TEST(KeyCheck, NearestKeyOnlyForLikelyTypos) {
  EXPECT_EQ(nearest_key("rod_jerks", kLimits), "rod_jerk");
  EXPECT_EQ(nearest_key("sprocket_sped", kLimits), "sprocket_speed");
  EXPECT_EQ(nearest_key("resolutoin", {"image", "resolution", "origin"}), "resolution");
  EXPECT_EQ(nearest_key("colour", kLimits), "");
  EXPECT_EQ(nearest_key("x", {"image"}), "");
}

TEST(KeyCheck, KnownUniqueKeysPass) {
  EXPECT_EQ(check_keys({{"rod_speed", 3}, {"rod_jerk", 4}}, kLimits, "limits"), "");
  EXPECT_EQ(check_keys({}, kLimits), "");
}

TEST(KeyCheck, UnknownKeyNamesLineMappingAndTheKeyMeant) {
  EXPECT_EQ(check_keys({{"rod_speed", 3}, {"rod_jerks", 7}}, kLimits, "limits"),
            "line 7: unknown key 'rod_jerks' in limits (did you mean 'rod_jerk'?)");
  EXPECT_EQ(check_keys({{"colour", 2}}, {"name", "geometry"}),
            "line 2: unknown key 'colour' (known keys: name, geometry)");
  EXPECT_EQ(check_keys({{"colour", 0}}, {"name"}), "unknown key 'colour' (known keys: name)");
}

TEST(KeyCheck, DuplicateKeyNamesBothLines) {
  EXPECT_EQ(check_keys({{"rod_speed", 4}, {"rod_accel", 5}, {"rod_speed", 9}}, kLimits, "limits"),
            "line 9: duplicate key 'rod_speed' in limits (first on line 4)");
}

TEST(KeyCheck, FirstProblemInFileOrderIsReported) {
  EXPECT_EQ(check_keys({{"rod_speed", 1}, {"rod_speed", 2}, {"bogus", 3}}, kLimits),
            "line 2: duplicate key 'rod_speed' (first on line 1)");
}

}  // namespace
}  // namespace holoplan::core
