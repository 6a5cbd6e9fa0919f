#pragma once
// A fixed-size, never-null error message for a driver's last_error(): set with printf-style
// formatting, no allocation (drivers set it on the hot path when they count a drop).
#include <cstdarg>
#include <cstdio>

namespace plv::drivers {

class ErrorText {
 public:
  ErrorText() { buf_[0] = '\0'; }
  __attribute__((format(printf, 2, 3))) void set(const char* fmt, ...) {
    va_list args;
    va_start(args, fmt);
    std::vsnprintf(buf_, sizeof buf_, fmt, args);
    va_end(args);
  }
  const char* text() const { return buf_; }
  bool empty() const { return buf_[0] == '\0'; }

 private:
  char buf_[256];
};

}  // namespace plv::drivers
