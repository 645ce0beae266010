// The state behind aerial_context: integration grid, camera, thread count, render caches.
// Read-only during computation (all const methods are safe to call concurrently); set_camera
// needs external synchronisation.
#pragma once

#include <cstdint>
#include <memory>

#include "core/io/image_limits.hpp"
#include "core/render/render_cache.hpp"
#include "core/spectral/grid.hpp"
#include "core/spectral/sensitivity.hpp"

namespace aerial {

// A context's settings and their defaults (aerial_context_options_defaults copies these).
struct ContextOptions {
  double wavelength_step_nm = 5.0;  // integration step over 380–780 nm; must divide 400
  int thread_count = 0;             // worker threads for image kernels; 0: all cores
  std::int64_t max_image_pixels = kDefaultMaxImagePixels;  // the decoders' pixel limit
};

class Context {
 public:
  // max_image_pixels: the decoders' pixel limit for images loaded through this context (0 = the
  // default; core/io/image_limits.hpp).
  Context(double wavelength_step_nm, int thread_count, std::int64_t max_image_pixels = 0);

  void set_camera(CameraSensitivity camera);  // recomputes the response, clears caches

  const CameraSensitivity& camera() const { return camera_; }
  const SpectralGrid& grid() const { return grid_; }
  const CameraResponse& response() const { return response_; }
  double wavelength_step_nm() const { return step_nm_; }
  int thread_count() const { return thread_count_; }  // ≥ 1
  std::int64_t max_image_pixels() const { return max_image_pixels_; }

  // Per-atmosphere tables for the CPU render kernels (thread-safe, see render_cache.hpp).
  RenderCache& render_cache() const { return *render_cache_; }

 private:
  double step_nm_;
  int thread_count_;
  std::int64_t max_image_pixels_;
  SpectralGrid grid_;
  CameraSensitivity camera_;
  CameraResponse response_;
  std::unique_ptr<RenderCache> render_cache_;
};

}  // namespace aerial
