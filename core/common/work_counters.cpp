#include "core/common/work_counters.hpp"

namespace aerial {

WorkCounters& work_counters() {
  static WorkCounters counters;
  return counters;
}

}  // namespace aerial
