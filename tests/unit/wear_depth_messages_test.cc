// A wear run's depth along the profiles travels as WearDepth messages (GetWearDepth, the job's
// wear-depth events): split into stretches within a message budget and joined again, it is the
// run's to the bit, and a message out of order or short of a law is refused, naming the field.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "api/jobspec.h"

namespace wheelwear::api {
namespace {

using ::testing::HasSubstr;

// Four wheels on grids of their own lengths (own profiles), the usfd law left without depths
// (as a run that never accumulated it).
simulation::CaseResult Depths() {
  simulation::CaseResult r;
  const size_t sizes[4] = {7, 1, 0, 12};
  for (int w = 0; w < 4; ++w) {
    for (size_t i = 0; i < sizes[w]; ++i) {
      r.wheels[w].wear_grid_y_m.push_back(-0.06 + 0.001 * static_cast<double>(i) + 1e-5 * w);
      r.wheels[w].laws[0].depth_mm_per_10000km.push_back(0.1 * static_cast<double>(i * i) + w);
      r.wheels[w].laws[1].depth_mm_per_10000km.push_back(1.0 / (1.0 + static_cast<double>(i)));
    }
  }
  return r;
}

// One wheel's elements and one law's depths along them, joined from the messages.
std::vector<double> Joined(const std::vector<wheelwear::v1::WearDepth>& messages, int wheel,
                           int law) {
  std::vector<double> out;
  for (const auto& d : messages) {
    if (static_cast<int>(d.wheel()) != wheel + 1) continue;
    const auto& values = law < 0 ? d.y_m() : d.laws(law).depth_mm_per_10000km();
    out.insert(out.end(), values.begin(), values.end());
  }
  return out;
}

TEST(WearDepthMessages, StretchesWithinTheBudgetJoinToTheRunsDepths) {
  const simulation::CaseResult r = Depths();
  for (size_t budget : {4u, 9u, 13u, 4096u}) {
    const std::vector<wheelwear::v1::WearDepth> messages = ToWearDepth(r, budget);
    std::vector<wheelwear::v1::WearDepth> back;
    for (const auto& d : messages) {
      const size_t values = static_cast<size_t>(d.y_m_size()) * (1 + wear::kWearLawCount);
      // Four values per element: a budget below that still sends one element a message.
      EXPECT_LE(values, std::max<size_t>(budget, 1 + wear::kWearLawCount)) << budget;
      ASSERT_EQ(AddWearDepth(d, &back), std::nullopt) << budget;
    }
    for (int w = 0; w < 4; ++w) {
      EXPECT_EQ(Joined(back, w, -1), r.wheels[w].wear_grid_y_m) << w;
      for (int k = 0; k < 2; ++k) {
        EXPECT_EQ(Joined(back, w, k), r.wheels[w].laws[k].depth_mm_per_10000km);
      }
      // The law without depths reads as zero along the grid.
      EXPECT_EQ(Joined(back, w, 2), std::vector<double>(r.wheels[w].wear_grid_y_m.size(), 0.0));
    }
  }
  // 13 values a message are 3 elements: LF's 7 in 3 messages, RF's 1 in 1, LR none, RR's 12 in 4.
  EXPECT_EQ(ToWearDepth(r, 13).size(), 8u);
}

TEST(WearDepthMessages, AMessageOutOfOrderOrShortOfALawIsRefusedNamingTheField) {
  const std::vector<wheelwear::v1::WearDepth> messages = ToWearDepth(Depths(), 8);
  ASSERT_GE(messages.size(), 2u);
  std::vector<wheelwear::v1::WearDepth> r;
  auto skipped = AddWearDepth(messages[1], &r);
  ASSERT_TRUE(skipped.has_value());
  EXPECT_THAT(*skipped, HasSubstr("first_element: 2 does not follow the 0 elements"));

  wheelwear::v1::WearDepth short_law = messages[0];
  short_law.mutable_laws(1)->mutable_depth_mm_per_10000km()->RemoveLast();
  auto error = AddWearDepth(short_law, &r);
  ASSERT_TRUE(error.has_value());
  EXPECT_THAT(*error, HasSubstr("laws[1].depth_mm_per_10000km: 1 values for 2 elements"));

  wheelwear::v1::WearDepth no_wheel = messages[0];
  no_wheel.set_wheel(wheelwear::v1::WHEEL_UNSPECIFIED);
  error = AddWearDepth(no_wheel, &r);
  ASSERT_TRUE(error.has_value());
  EXPECT_THAT(*error, HasSubstr("wheel: must be LF, RF, LR or RR"));
  // Nothing refused was taken in.
  EXPECT_TRUE(r.empty());
}

}  // namespace
}  // namespace wheelwear::api
