// The opaque aerial_context: a thin shell around aerial::Context.
#pragma once

#include <atomic>
#include <cstdint>

#include "aerial/aerial.h"
#include "capi/src/firewall.hpp"
#include "core/atmosphere/atmosphere.hpp"
#include "core/context/context.hpp"

struct aerial_context {
  aerial_context(double step_nm, int threads, std::int64_t max_image_pixels)
      : impl(step_nm, threads, max_image_pixels) {}
  aerial::Context impl;
  // Calls using the context now (≥ 0), or -1 while one changes it (aerial_context_set_camera…).
  mutable std::atomic<std::int64_t> users{0};
};

namespace aerial::capi {

// Validated translation of the public atmosphere struct (NULL → error naming `name`).
Atmosphere to_core_atmosphere(const aerial_atmosphere* a, const char* name);

// A call's use of a context (NULL → error naming `name`): many at once; while one changes the
// context, BusyError.
class ContextUse {
 public:
  ContextUse(const aerial_context* c, const char* name);
  ~ContextUse() { c_->users.fetch_sub(1, std::memory_order_release); }
  ContextUse(const ContextUse&) = delete;
  ContextUse& operator=(const ContextUse&) = delete;
  const Context& operator*() const { return c_->impl; }
  const Context* operator->() const { return &c_->impl; }

 private:
  const aerial_context* c_;
};

// A call that changes a context: only while no other call uses it, else BusyError.
class ContextChange {
 public:
  ContextChange(aerial_context* c, const char* name);
  ~ContextChange() { c_->users.store(0, std::memory_order_release); }
  ContextChange(const ContextChange&) = delete;
  ContextChange& operator=(const ContextChange&) = delete;
  Context& operator*() const { return c_->impl; }
  Context* operator->() const { return &c_->impl; }

 private:
  aerial_context* c_;
};

}  // namespace aerial::capi
