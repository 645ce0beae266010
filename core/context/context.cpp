#include "core/context/context.hpp"

#include <thread>

#include "core/common/error.hpp"
#include "core/io/image_limits.hpp"

namespace aerial {

Context::Context(double step_nm, int thread_count, std::int64_t max_image_pixels)
    : step_nm_(step_nm),
      max_image_pixels_(checked_max_image_pixels(max_image_pixels, "max_image_pixels")),
      grid_(make_grid(step_nm)),
      render_cache_(std::make_unique<RenderCache>()) {
  if (thread_count < 0 || thread_count > 1024)
    fail(ErrorKind::InvalidArgument, "thread_count = ", thread_count, ": must be in [0, 1024]");
  thread_count_ = thread_count > 0
                      ? thread_count
                      : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  set_camera(builtin_camera("srgb"));
}

void Context::set_camera(CameraSensitivity camera) {
  CameraResponse response = make_response(camera, grid_);
  camera_ = std::move(camera);
  response_ = std::move(response);
  render_cache_->clear();
}

}  // namespace aerial
