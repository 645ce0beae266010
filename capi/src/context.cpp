// aerial_context and camera selection.
#include "capi/src/context.hpp"

#include <new>

#include "capi/src/firewall.hpp"
#include "core/spectral/sensitivity.hpp"

namespace aerial::capi {

static_assert(AERIAL_SCATTERING_MODEL_MORALES2014 ==
              static_cast<int>(ScatteringModel::Morales2014));
static_assert(AERIAL_SCATTERING_MODEL_ZHAO == static_cast<int>(ScatteringModel::Zhao));
static_assert(AERIAL_SCATTERING_MODEL_PREETHAM1999 ==
              static_cast<int>(ScatteringModel::Preetham1999));

Atmosphere to_core_atmosphere(const aerial_atmosphere* a, const char* name) {
  check_struct(a, name);
  Atmosphere out;
  out.turbidity = a->turbidity;
  out.observer_height_m = a->observer_height_m;
  if (a->scattering_model < 0 || a->scattering_model > 2)
    fail(ErrorKind::InvalidArgument, name, "->scattering_model = ", a->scattering_model,
         ": expected AERIAL_SCATTERING_MODEL_MORALES2014 (0), _ZHAO (1) or _PREETHAM1999 (2)");
  out.model = static_cast<ScatteringModel>(a->scattering_model);
  check_atmosphere(out, name);
  return out;
}

ContextUse::ContextUse(const aerial_context* c, const char* name) : c_(c) {
  check_not_null(c, name);
  std::int64_t n = c->users.load(std::memory_order_relaxed);
  do {
    if (n < 0)
      throw BusyError{std::string(name) + " is being changed by another thread (" +
                      "aerial_context_set_camera…): use it once that call has returned"};
  } while (!c->users.compare_exchange_weak(n, n + 1, std::memory_order_acquire,
                                           std::memory_order_relaxed));
}

ContextChange::ContextChange(aerial_context* c, const char* name) : c_(c) {
  check_not_null(c, name);
  std::int64_t idle = 0;
  if (!c->users.compare_exchange_strong(idle, -1, std::memory_order_acquire,
                                        std::memory_order_relaxed))
    throw BusyError{std::string(name) + " is in use by another thread (" +
                    (idle < 0 ? std::string("being changed") : std::to_string(idle) + " call(s)") +
                    "): a call that changes a context needs it idle"};
}

}  // namespace aerial::capi

using namespace aerial;
using namespace aerial::capi;

extern "C" {

aerial_status aerial_context_options_defaults(aerial_context_options* o) {
  AERIAL_TRY
  check_not_null(o, "options");
  const ContextOptions c;  // core's defaults are the ABI's
  o->struct_size = sizeof(*o);
  o->wavelength_step_nm = c.wavelength_step_nm;
  o->thread_count = c.thread_count;
  o->max_image_pixels = c.max_image_pixels;
  AERIAL_CATCH
}

aerial_status aerial_context_create(const aerial_context_options* options,
                                    aerial_context** context) {
  AERIAL_TRY
  check_not_null(context, "context");
  *context = nullptr;
  aerial_context_options d;
  aerial_context_options_defaults(&d);
  aerial_context_options o = d;
  if (options) {
    check_struct(options, "options");
    o = read_struct(options, d);
  }
  *context = new aerial_context(o.wavelength_step_nm, o.thread_count, o.max_image_pixels);
  AERIAL_CATCH
}

aerial_status aerial_context_max_image_pixels(const aerial_context* context,
                                              int64_t* max_image_pixels) {
  AERIAL_TRY
  const ContextUse c(context, "context");
  check_not_null(max_image_pixels, "max_image_pixels");
  *max_image_pixels = c->max_image_pixels();
  AERIAL_CATCH
}

aerial_status aerial_context_destroy(aerial_context* context) {
  if (!context) return AERIAL_OK;
  // Idle → being changed, for good: a call that starts meanwhile gets BUSY, not a freed context.
  // Not AERIAL_TRY: a destroy that succeeds leaves aerial_last_error() as it was.
  std::int64_t idle = 0;
  if (!context->users.compare_exchange_strong(idle, -1, std::memory_order_acquire,
                                              std::memory_order_relaxed)) {
    try {
      throw BusyError{
          std::string("context is in use by another thread (") +
          (idle < 0 ? std::string("being changed") : std::to_string(idle) + " call(s)") +
          "): not destroyed (destroy it once those calls have returned)"};
    } catch (...) {
      return handle_current_exception();
    }
  }
  delete context;
  return AERIAL_OK;
}

aerial_status aerial_context_set_camera(aerial_context* context, const char* name) {
  AERIAL_TRY
  check_not_null(context, "context");
  check_not_null(name, "name");
  CameraSensitivity s = builtin_camera(name);
  const ContextChange c(context, "context");
  c->set_camera(std::move(s));
  AERIAL_CATCH
}

aerial_status aerial_context_set_camera_sensitivity(aerial_context* context,
                                                    const double* wavelength_nm, const double* rgb,
                                                    int64_t count, const char* label) {
  AERIAL_TRY
  check_not_null(context, "context");
  check_not_null(wavelength_nm, "wavelength_nm");
  check_not_null(rgb, "rgb");
  if (count < 2 || count > 100000)
    fail(ErrorKind::InvalidArgument, "count = ", count, ": must be in [2, 100000]");
  std::vector<double> wl(wavelength_nm, wavelength_nm + count);
  std::vector<std::array<double, 3>> v(count);
  for (int64_t i = 0; i < count; ++i) v[i] = {rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]};
  CameraSensitivity s = make_sensitivity(label ? label : "user", std::move(wl), std::move(v));
  s.source = "caller array";
  const ContextChange c(context, "context");
  c->set_camera(std::move(s));
  AERIAL_CATCH
}

aerial_status aerial_context_load_camera_csv(aerial_context* context, const char* path) {
  AERIAL_TRY
  check_not_null(context, "context");
  check_not_null(path, "path");
  CameraSensitivity s = load_sensitivity_csv(path);
  const ContextChange c(context, "context");
  c->set_camera(std::move(s));
  AERIAL_CATCH
}

aerial_status aerial_context_camera_name(const aerial_context* context, char* buffer,
                                         int32_t capacity) {
  AERIAL_TRY
  const ContextUse c(context, "context");
  copy_string(c->camera().name, buffer, capacity, "buffer");
  AERIAL_CATCH
}

aerial_status aerial_camera_count(int64_t* count) {
  AERIAL_TRY
  check_not_null(count, "count");
  *count = static_cast<int64_t>(builtin_cameras().size());
  AERIAL_CATCH
}

aerial_status aerial_camera_describe(int64_t index, aerial_camera_info* info) {
  AERIAL_TRY
  check_struct(info, "info");
  const auto& all = builtin_cameras();
  if (index < 0 || index >= static_cast<int64_t>(all.size()))
    fail(ErrorKind::InvalidArgument, "index = ", index, ": must be in [0, ", all.size(), ")");
  const CameraSensitivity& c = all[static_cast<std::size_t>(index)];
  std::memset(info, 0, sizeof(*info));
  info->struct_size = sizeof(*info);
  std::strncpy(info->name, c.name.c_str(), sizeof(info->name) - 1);
  std::strncpy(info->source, c.source.c_str(), sizeof(info->source) - 1);
  info->wavelength_min_nm = c.wavelength_nm.front();
  info->wavelength_max_nm = c.wavelength_nm.back();
  AERIAL_CATCH
}

}  // extern "C"
