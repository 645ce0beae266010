// Per-atmosphere tables cached for the CPU render kernels (owned by the render work; see issue 4).
// Placeholder interface: clear() is what Context needs.
#pragma once

namespace aerial {

class RenderCache {
 public:
  void clear() {}
};

}  // namespace aerial
