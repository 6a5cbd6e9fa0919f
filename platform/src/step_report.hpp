#pragma once
// Private to platform/src: filling a StepReport (rt_setup.cpp, thread.cpp).
#include <cstdarg>
#include <cstdio>

#include "plv/platform/rt_setup.hpp"

namespace plv::platform::detail {

__attribute__((format(printf, 3, 4))) inline void set_step(StepReport& r, StepStatus s, const char* fmt, ...) {
  r.status = s;
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(r.detail, sizeof r.detail, fmt, ap);
  va_end(ap);
}

}  // namespace plv::platform::detail
