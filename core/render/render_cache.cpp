#include "core/render/render_cache.hpp"

#include "core/render/attenuation.hpp"

namespace aerial {

namespace {
bool same(const Atmosphere& a, const Atmosphere& b) {
  return a.turbidity == b.turbidity && a.observer_height_m == b.observer_height_m &&
         a.model == b.model;
}
}  // namespace

std::shared_ptr<const RenderAtmosphere> RenderCache::get(const CameraResponse& response,
                                                         const Atmosphere& atmosphere) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const Entry& e : entries_)
    if (same(e.atmosphere, atmosphere)) return e.value;
  // Horizontal path at the observer height, as the paper renders (Sect. 2.4).
  auto model = std::make_shared<const AttenuationModel>(response, atmosphere);
  auto value =
      make_render_atmosphere([model](double distance_m) { return model->gamma(distance_m, 0.0); });
  if (entries_.size() >= kCapacity) entries_.erase(entries_.begin());
  entries_.push_back({atmosphere, value});
  ++builds_;
  return value;
}

void RenderCache::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  entries_.clear();
}

std::size_t RenderCache::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.size();
}

std::uint64_t RenderCache::builds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return builds_;
}

}  // namespace aerial
