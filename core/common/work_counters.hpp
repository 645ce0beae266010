// Counts of work done, process-wide, for the tests that bound it (tests/capi/bounded_work_test.cpp,
// tests/capi/decode_limits_test.cpp): a bound is checked as a count, not as elapsed time. Relaxed
// atomic adds, once per call (never per pixel or per draw). Read through the test seam
// capi/src/testing_hooks.h; not part of the public C ABI.
#pragma once

#include <atomic>
#include <cstdint>

namespace aerial {

struct WorkCounters {
  std::atomic<std::int64_t> sky_draws{0};      // pixels drawn by sample_sky (estimate.cpp)
  std::atomic<std::int64_t> image_decodes{0};  // PNG/JPEG/EXR decodes started (past the header)
  std::atomic<std::int64_t> image_bytes{0};    // bytes of decoded-image buffers allocated
  std::atomic<std::int64_t> file_syncs{0};     // fsync calls of write_file_replace (file_write.hpp)
};

WorkCounters& work_counters();

inline void count_work(std::atomic<std::int64_t>& counter, std::int64_t n) {
  counter.fetch_add(n, std::memory_order_relaxed);
}

}  // namespace aerial
