// Per-atmosphere tables cached for the CPU render kernels. A Context owns one; the
// camera response is the context's, so Context::set_camera clears it.
//
// Thread safety: get() may be called concurrently (a mutex guards the map; a miss builds the
// entry under the lock, a hit copies a shared_ptr and allocates nothing). Entries are immutable
// and shared, so an entry evicted or cleared while a call uses it stays alive until that call ends.
// clear() needs the same external synchronisation as the context change that calls it.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "core/atmosphere/atmosphere.hpp"
#include "core/render/render_atmosphere.hpp"
#include "core/spectral/grid.hpp"

namespace aerial {

class RenderCache {
 public:
  static constexpr std::size_t kCapacity = 16;  // atmospheres kept; the oldest goes first

  // The tables for atmosphere (validated by AttenuationModel) seen through response.
  std::shared_ptr<const RenderAtmosphere> get(const CameraResponse& response,
                                              const Atmosphere& atmosphere);
  void clear();
  std::size_t size() const;
  std::uint64_t builds() const;  // entries built so far (a test checks reuse)

 private:
  struct Entry {
    Atmosphere atmosphere;
    std::shared_ptr<const RenderAtmosphere> value;
  };
  mutable std::mutex mutex_;
  std::vector<Entry> entries_;  // insertion order
  std::uint64_t builds_ = 0;
};

}  // namespace aerial
