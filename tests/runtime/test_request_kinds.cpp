// The request-kind table (types/request_kinds.hpp) and what derives from it: names, parsing,
// the fields each kind reads, the loop's categories and the wire mapping.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "types/motion_names.hpp"
#include "dds/conversions.hpp"
#include "types/request_kinds.hpp"

namespace helix::runtime {
namespace {

TEST(RequestKinds, EveryKindHasOneNameThatParsesBackToIt) {
  std::set<std::string> names, commands;
  for (const RequestKindInfo& row : kRequestKinds) {
    ASSERT_TRUE(is_known(row.kind));
    EXPECT_STREQ(to_string(row.kind), row.name);
    RequestKind parsed{};
    ASSERT_TRUE(parse_request_kind(row.name, parsed)) << row.name;
    EXPECT_EQ(parsed, row.kind);
    EXPECT_TRUE(names.insert(row.name).second) << "two kinds named " << row.name;
    EXPECT_TRUE(commands.insert(row.command).second) << "two kinds with the subcommand " << row.command;
    EXPECT_GT(std::string(row.help).size(), 0u) << row.name;
  }
  EXPECT_EQ(names.size(), static_cast<size_t>(kRequestKindCount));
  RequestKind untouched = RequestKind::kStop;
  EXPECT_FALSE(parse_request_kind("move_joint", untouched));
  EXPECT_FALSE(parse_request_kind("", untouched));
  EXPECT_EQ(untouched, RequestKind::kStop);
  EXPECT_FALSE(is_known(static_cast<RequestKind>(kRequestKindCount)));
  EXPECT_STREQ(to_string(static_cast<RequestKind>(200)), "unknown");
}

TEST(RequestKinds, TheNamesOfTheShippedKindsStay) {
  // Scripts, logs and replies carry these names: renaming one breaks users' files.
  EXPECT_STREQ(to_string(RequestKind::kMoveJoints), "move_joints");
  EXPECT_STREQ(to_string(RequestKind::kMovePose), "move_pose");
  EXPECT_STREQ(to_string(RequestKind::kMovePoint), "move_point");
  EXPECT_STREQ(to_string(RequestKind::kStop), "stop");
  EXPECT_STREQ(to_string(RequestKind::kHold), "hold");
  EXPECT_STREQ(to_string(RequestKind::kRecover), "recover");
  EXPECT_STREQ(to_string(RequestKind::kExecuteTrajectory), "execute_trajectory");
  EXPECT_STREQ(to_string(RequestKind::kMoveLinear), "move_linear");
}

TEST(RequestKinds, TheFieldsEachKindReads) {
  EXPECT_TRUE(uses(RequestKind::kMoveJoints, kUsesJointTarget));
  EXPECT_FALSE(uses(RequestKind::kMoveJoints, kUsesPose));
  EXPECT_TRUE(uses(RequestKind::kMovePose, kUsesIkMethod));
  EXPECT_FALSE(uses(RequestKind::kMoveLinear, kUsesIkMethod));
  EXPECT_TRUE(uses(RequestKind::kMoveLinear, kNeedsSixJoints));
  EXPECT_TRUE(uses(RequestKind::kMovePoint, kUsesPoint));
  EXPECT_TRUE(uses(RequestKind::kExecuteTrajectory, kUsesWaypoints));
  for (RequestKind k : {RequestKind::kStop, RequestKind::kHold, RequestKind::kRecover}) {
    EXPECT_FALSE(uses(k, kUsesSpeedScale)) << to_string(k);
  }
  EXPECT_TRUE(uses(RequestKind::kStop, kBrakes));
  EXPECT_TRUE(uses(RequestKind::kHold, kBrakes));
  EXPECT_FALSE(uses(static_cast<RequestKind>(99), kUsesSpeedScale));
}

TEST(RequestKinds, CategoriesAreIdleEachKindThenFault) {
  EXPECT_EQ(kTickCategories, kRequestKindCount + 2);
  EXPECT_STREQ(category_name(kCategoryIdle), "idle");
  EXPECT_STREQ(category_name(kCategoryFault), "fault");
  std::set<int> seen{kCategoryIdle, kCategoryFault};
  for (const RequestKindInfo& row : kRequestKinds) {
    const int c = tick_category(row.kind);
    EXPECT_STREQ(category_name(c), row.name);
    EXPECT_TRUE(seen.insert(c).second) << row.name;
    EXPECT_GT(c, kCategoryIdle);
    EXPECT_LT(c, kTickCategories);
  }
  EXPECT_STREQ(category_name(kTickCategories), "unknown");
  EXPECT_STREQ(category_name(-1), "unknown");
}

// Every kind goes onto the wire and comes back as itself, but the one that needs waypoints,
// which its own topic carries: refused here with where it belongs.
TEST(RequestKinds, EveryKindRoundTripsThroughTheWire) {
  for (const RequestKindInfo& row : kRequestKinds) {
    MotionRequest r;
    r.id = 7;
    r.kind = row.kind;
    msg::MotionRequest wire;
    dds::to_idl(r, wire);
    MotionRequest back;
    Reason why{};
    const bool ok = dds::from_idl(wire, back, why);
    if (uses(row.kind, kUsesWaypoints)) {
      EXPECT_FALSE(ok) << row.name;
      EXPECT_NE(std::string(why.data()).find("comes on the trajectory_request topic"), std::string::npos) << why.data();
    } else {
      ASSERT_TRUE(ok) << row.name << ": " << why.data();
      EXPECT_EQ(back.kind, row.kind) << row.name;
    }
  }
  // The wire values clients already send keep their meaning.
  msg::MotionRequest wire;
  dds::to_idl(MotionRequest{}, wire);
  MotionRequest back;
  Reason why{};
  wire.kind(static_cast<msg::RequestKind>(7));
  ASSERT_TRUE(dds::from_idl(wire, back, why)) << why.data();
  EXPECT_EQ(back.kind, RequestKind::kMoveLinear);
  wire.kind(static_cast<msg::RequestKind>(3));
  ASSERT_TRUE(dds::from_idl(wire, back, why)) << why.data();
  EXPECT_EQ(back.kind, RequestKind::kStop);
  wire.kind(static_cast<msg::RequestKind>(9));
  EXPECT_FALSE(dds::from_idl(wire, back, why));
  EXPECT_NE(std::string(why.data()).find("unknown request kind 9"), std::string::npos) << why.data();
}

}  // namespace
}  // namespace helix::runtime
