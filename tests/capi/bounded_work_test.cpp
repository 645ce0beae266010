// Bounded work. The sampler allowed 1000·N + 10^5 draws, so sample_count = 10^6
// on a black sky ran 10^9 draws. sample_count is now at most 100000 (INVALID_ARGUMENT naming it
// beyond) and the draw budget is capped at 4·10^6. The bound is checked as a count of the work done
// (the library's draw counter, capi/src/testing_hooks.h), not as elapsed time: a machine that is
// slow or loaded cannot fail it, and an unbounded sampler cannot pass it.
#include <gtest/gtest.h>
#include <sys/mman.h>

#include <cstdint>
#include <string>
#include <vector>

#include "aerial/aerial.h"
#include "capi/src/testing_hooks.h"

namespace {

constexpr int kSide = 512;
// The sampler's draw budget: min(1000·N + 100000, kMaxSampleDraws) (core/estimate/sky_sampler.hpp).
constexpr int64_t kMaxSampleDraws = 4000000;
constexpr int32_t kMaxSampleCount = 100000;

int64_t draws_so_far() {
  aerial_testing_work_counts c{};
  aerial_testing_work_counts_get(&c);
  return c.sky_draws;
}

// An estimate of a 512² fisheye sky from `pixels` with `sample_count` samples; *draws: how many
// pixels the sampler drew.
aerial_status estimate(const unsigned char* pixels, int32_t sample_count, int64_t* draws) {
  aerial_image_view view{
      const_cast<unsigned char*>(pixels), kSide, kSide, kSide * 3, AERIAL_PIXEL_FORMAT_RGB8,
      AERIAL_TRANSFER_FUNCTION_SRGB};
  aerial_projection proj;
  aerial_projection_defaults(&proj);
  proj.width = proj.height = kSide;
  aerial_estimate_options o;
  aerial_estimate_options_defaults(&o);
  o.sample_count = sample_count;
  aerial_estimate_result r;
  aerial_estimate_result_defaults(&r);
  const int64_t before = draws_so_far();
  const aerial_status s =
      aerial_turbidity_estimate(&view, &proj, aerial_direction{0.7, 2.3}, &o, &r);
  *draws = draws_so_far() - before;
  return s;
}

}  // namespace

TEST(BoundedWork, SampleCountAboveTheLimitIsRefusedBeforeAnyPixelIsRead) {
  // The frame's pixels are unreadable (PROT_NONE): reading one would end the test with SIGSEGV.
  const std::size_t bytes = static_cast<std::size_t>(kSide) * kSide * 3;
  void* unreadable = mmap(nullptr, bytes, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(unreadable, MAP_FAILED);
  int64_t draws = -1;
  EXPECT_EQ(estimate(static_cast<unsigned char*>(unreadable), 10 * kMaxSampleCount, &draws),
            AERIAL_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(aerial_last_error()).find("sample_count"), std::string::npos)
      << aerial_last_error();
  EXPECT_EQ(draws, 0);
  munmap(unreadable, bytes);
}

TEST(BoundedWork, LargestSampleCountOnABlackSkySpendsExactlyTheDrawBudget) {
  const std::vector<unsigned char> black(static_cast<std::size_t>(kSide) * kSide * 3, 0);
  int64_t draws = -1;
  EXPECT_EQ(estimate(black.data(), kMaxSampleCount, &draws), AERIAL_ERROR_NO_DATA);
  EXPECT_NE(std::string(aerial_last_error()).find("draws"), std::string::npos)
      << aerial_last_error();
  // A black sky keeps no sample, so the sampler stops only at its budget: exactly the cap (an
  // uncapped budget would be 1000·N + 10^5 = 1.001·10^8).
  EXPECT_EQ(draws, kMaxSampleDraws) << "the draw budget is not bounded";
  // ... and the count in the message is the same one.
  EXPECT_NE(
      std::string(aerial_last_error()).find(" after " + std::to_string(kMaxSampleDraws) + " draws"),
      std::string::npos)
      << aerial_last_error();
}

TEST(BoundedWork, ASmallSampleCountDrawsWithinItsOwnBudget) {
  // N = 100 on the black sky: the budget is 1000·100 + 10^5 = 2·10^5 draws, far below the cap.
  const std::vector<unsigned char> black(static_cast<std::size_t>(kSide) * kSide * 3, 0);
  int64_t draws = -1;
  EXPECT_EQ(estimate(black.data(), 100, &draws), AERIAL_ERROR_NO_DATA);
  EXPECT_EQ(draws, 1000 * 100 + 100000);
}
