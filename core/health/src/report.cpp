#include "plv/health/report.hpp"

#include <algorithm>
#include <cstdio>

namespace plv::health {
namespace {

std::vector<const Finding*> ordered(const Registry& reg) {
  std::vector<const Finding*> out;
  out.reserve(static_cast<std::size_t>(reg.size()));
  for (const Finding& f : reg) {
    if (f.severity == Severity::kRefusal) out.push_back(&f);
  }
  for (const Finding& f : reg) {
    if (f.severity == Severity::kWarning) out.push_back(&f);
  }
  return out;
}

}  // namespace

std::vector<FindingRecord> records(const Registry& reg) {
  std::vector<FindingRecord> out;
  for (const Finding* f : ordered(reg)) {
    FindingRecord r;
    r.code = to_string(f->code);
    r.severity = to_string(f->severity);
    r.source = f->source;
    r.message = f->message;
    r.count = f->count;
    r.has_time = f->first_t_ns != kNoTime;
    if (r.has_time) {
      r.first_t_s = ns_to_s(f->first_t_ns);
      r.last_t_s = ns_to_s(f->last_t_ns);
    }
    out.push_back(std::move(r));
  }
  return out;
}

std::string format_console(const Registry& reg, int max_lines) {
  std::string out;
  const std::vector<const Finding*> all = ordered(reg);
  const std::size_t shown = max_lines < 0 ? 0 : std::min(all.size(), static_cast<std::size_t>(max_lines));
  char buf[160];
  for (std::size_t i = 0; i < shown; ++i) {
    const Finding& f = *all[i];
    out += to_string(f.severity);
    out += " [";
    out += to_string(f.code);
    out += "] ";
    if (f.source[0] != '\0') {
      out += f.source;
      out += ": ";
    }
    out += f.message;
    if (f.first_t_ns != kNoTime) {
      std::snprintf(buf, sizeof(buf), " (x%llu, t %.3f .. %.3f s)", static_cast<unsigned long long>(f.count),
                    ns_to_s(f.first_t_ns), ns_to_s(f.last_t_ns));
    } else {
      std::snprintf(buf, sizeof(buf), " (x%llu)", static_cast<unsigned long long>(f.count));
    }
    out += buf;
    out += '\n';
  }
  if (shown < all.size()) {
    std::uint64_t more = 0;
    for (std::size_t i = shown; i < all.size(); ++i) more += all[i]->count;
    std::snprintf(buf, sizeof(buf), "... and %zu more distinct findings (%llu occurrences)\n", all.size() - shown,
                  static_cast<unsigned long long>(more));
    out += buf;
  }
  if (reg.dropped() > 0) {
    std::snprintf(
        buf, sizeof(buf), "... and %llu occurrences (%llu refusals) of findings the full registry could not store\n",
        static_cast<unsigned long long>(reg.dropped()), static_cast<unsigned long long>(reg.dropped_refusals()));
    out += buf;
  }
  return out;
}

}  // namespace plv::health
