#pragma once
// The warning registry: every finding of a run, deduplicated by (code, source, severity), with a count
// and the first and last time. Fixed capacity, fixed-size message buffers: record() never allocates,
// so the estimator thread may record (docs/health.md). Not thread safe: one registry per thread, and
// merge() them when the threads are done. ~26 KiB: keep it off small thread stacks.
#include <array>
#include <cstdarg>
#include <cstdint>

#include "plv/health/finding.hpp"

namespace plv::health {

class Registry {
 public:
  static constexpr int kCapacity = 64;

  /// Record one occurrence. The message (printf format) of the first occurrence is kept; later ones
  /// only raise the count and the last time. Returns the finding, or nullptr when the registry was full
  /// (then the occurrence is counted in dropped()).
  const Finding* record(Code code, Severity severity, const char* source, TimeNs t_ns, const char* fmt, ...)
      __attribute__((format(printf, 6, 7)));
  const Finding* vrecord(Code code, Severity severity, const char* source, TimeNs t_ns, const char* fmt,
                         std::va_list args) __attribute__((format(printf, 6, 0)));

  /// Add all of other's findings (counts and time ranges combine).
  void merge(const Registry& other);
  void clear();

  int size() const { return size_; }
  const Finding& operator[](int i) const { return items_[i]; }
  const Finding* begin() const { return items_.data(); }
  const Finding* end() const { return items_.data() + size_; }

  /// Occurrences that found the registry full (distinct findings beyond kCapacity).
  std::uint64_t dropped() const { return dropped_; }
  /// Of dropped(), the refusals: a refusal is never lost, has_refusal() still sees it.
  std::uint64_t dropped_refusals() const { return dropped_refusals_; }
  bool has_refusal() const;
  /// Occurrences of refusals (stored and dropped).
  std::uint64_t refusals() const;
  /// Total occurrences of a code (all sources and severities).
  std::uint64_t count(Code code) const;
  /// Total occurrences of a code with the given severity.
  std::uint64_t count(Code code, Severity severity) const;
  /// The first finding with this code (any source), or nullptr.
  const Finding* find(Code code) const;

 private:
  Finding* slot(Code code, Severity severity, const char* source, bool* created);

  std::array<Finding, kCapacity> items_{};
  int size_ = 0;
  std::uint64_t dropped_ = 0;
  std::uint64_t dropped_refusals_ = 0;
};

}  // namespace plv::health
