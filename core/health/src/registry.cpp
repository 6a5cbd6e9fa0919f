#include "plv/health/registry.hpp"

#include <cstdio>
#include <cstring>

namespace plv::health {
namespace {

void copy_truncated(char* dst, int size, const char* src) {
  if (src == nullptr) src = "";
  std::size_t n = std::strlen(src);
  if (n > static_cast<std::size_t>(size - 1)) n = static_cast<std::size_t>(size - 1);
  std::memcpy(dst, src, n);
  dst[n] = '\0';
}

void widen_time(Finding& f, TimeNs first, TimeNs last) {
  if (first != kNoTime && (f.first_t_ns == kNoTime || first < f.first_t_ns)) f.first_t_ns = first;
  if (last != kNoTime && (f.last_t_ns == kNoTime || last > f.last_t_ns)) f.last_t_ns = last;
}

}  // namespace

Finding* Registry::slot(Code code, Severity severity, const char* source, bool* created) {
  if (source == nullptr) source = "";
  *created = false;
  for (int i = 0; i < size_; ++i) {
    Finding& f = items_[i];
    if (f.code == code && f.severity == severity &&
        std::strncmp(f.source, source, static_cast<std::size_t>(Finding::kSourceSize - 1)) == 0) {
      return &f;
    }
  }
  if (size_ == kCapacity) return nullptr;
  Finding& f = items_[size_++];
  f = Finding{};
  f.code = code;
  f.severity = severity;
  copy_truncated(f.source, Finding::kSourceSize, source);
  *created = true;
  return &f;
}

const Finding* Registry::record(Code code, Severity severity, const char* source, TimeNs t_ns, const char* fmt, ...) {
  std::va_list args;
  va_start(args, fmt);
  const Finding* f = vrecord(code, severity, source, t_ns, fmt, args);
  va_end(args);
  return f;
}

const Finding* Registry::vrecord(Code code, Severity severity, const char* source, TimeNs t_ns, const char* fmt,
                                 std::va_list args) {
  bool created = false;
  Finding* f = slot(code, severity, source, &created);
  if (f == nullptr) {
    ++dropped_;
    if (severity == Severity::kRefusal) ++dropped_refusals_;
    return nullptr;
  }
  if (created) {
    if (fmt == nullptr) fmt = "";
    std::vsnprintf(f->message, Finding::kMessageSize, fmt, args);
  }
  ++f->count;
  widen_time(*f, t_ns, t_ns);
  return f;
}

void Registry::merge(const Registry& other) {
  for (const Finding& o : other) {
    bool created = false;
    Finding* f = slot(o.code, o.severity, o.source, &created);
    if (f == nullptr) {
      dropped_ += o.count;
      if (o.severity == Severity::kRefusal) dropped_refusals_ += o.count;
      continue;
    }
    if (created) std::memcpy(f->message, o.message, sizeof(f->message));
    f->count += o.count;
    widen_time(*f, o.first_t_ns, o.last_t_ns);
  }
  dropped_ += other.dropped_;
  dropped_refusals_ += other.dropped_refusals_;
}

void Registry::clear() {
  size_ = 0;
  dropped_ = 0;
  dropped_refusals_ = 0;
}

bool Registry::has_refusal() const {
  if (dropped_refusals_ > 0) return true;
  for (const Finding& f : *this) {
    if (f.severity == Severity::kRefusal) return true;
  }
  return false;
}

std::uint64_t Registry::refusals() const {
  std::uint64_t n = dropped_refusals_;
  for (const Finding& f : *this) {
    if (f.severity == Severity::kRefusal) n += f.count;
  }
  return n;
}

std::uint64_t Registry::count(Code code) const {
  std::uint64_t n = 0;
  for (const Finding& f : *this) {
    if (f.code == code) n += f.count;
  }
  return n;
}

std::uint64_t Registry::count(Code code, Severity severity) const {
  std::uint64_t n = 0;
  for (const Finding& f : *this) {
    if (f.code == code && f.severity == severity) n += f.count;
  }
  return n;
}

const Finding* Registry::find(Code code) const {
  for (const Finding& f : *this) {
    if (f.code == code) return &f;
  }
  return nullptr;
}

}  // namespace plv::health
