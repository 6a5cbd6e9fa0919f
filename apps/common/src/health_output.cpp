#include "plv/app/health_output.hpp"

#include <cerrno>
#include <cstring>

#include "plv/health/report.hpp"
#include "plv/time.hpp"

namespace plv::app {

using plv::health::HealthReason;

bool run_verdict(const plv::health::Registry& findings, const plv::health::HealthSummary& health, bool other_ok) {
  return other_ok && plv::health::run_ok(findings, health);
}

Json warnings_json(const plv::health::Registry& findings) {
  Json a = Json::array();
  for (const plv::health::FindingRecord& f : plv::health::records(findings)) {
    Json w;
    w["code"] = f.code;
    w["severity"] = f.severity;
    w["source"] = f.source;
    w["message"] = f.message;
    w["count"] = f.count;
    w["first_t_s"] = f.has_time ? json_time_s(f.first_t_s) : Json();
    w["last_t_s"] = f.has_time ? json_time_s(f.last_t_s) : Json();
    a.push_back(w);
  }
  if (findings.dropped() > 0) {
    // The registry was full: the occurrences it could not keep are a finding of their own.
    Json w;
    w["code"] = "registry_overflow";
    w["severity"] = findings.dropped_refusals() > 0 ? "refusal" : "warning";
    w["source"] = "health registry";
    w["message"] = std::to_string(findings.dropped()) + " occurrences of findings beyond the registry's " +
                   std::to_string(plv::health::Registry::kCapacity) + " distinct ones (" +
                   std::to_string(findings.dropped_refusals()) + " refusals)";
    w["count"] = findings.dropped();
    w["first_t_s"] = Json();
    w["last_t_s"] = Json();
    a.push_back(w);
  }
  return a;
}

Json health_json(const plv::health::HealthSummary& health) {
  Json h;
  h["final"] = plv::health::to_string(health.final_state);
  h["degraded_s"] = json_number(health.degraded_s);
  h["lost_s"] = json_number(health.lost_s);
  h["first_lost_t_s"] = health.ever_lost ? json_time_s(static_cast<double>(health.first_lost_t_ns) / 1e9) : Json();
  h["frames"] = health.frames;
  return h;
}

void add_health_json(Json& j, const plv::health::Registry& findings, const plv::health::HealthSummary& health,
                     bool other_ok) {
  j["ok"] = run_verdict(findings, health, other_ok);
  j["warnings"] = warnings_json(findings);
  j["health"] = health_json(health);
}

void print_health(std::FILE* out, const plv::health::Registry& findings, const plv::health::HealthSummary& health,
                  int max_lines) {
  std::uint64_t warnings = 0, refusals = 0;
  for (const plv::health::Finding& f : findings) {
    (f.severity == plv::health::Severity::kRefusal ? refusals : warnings) += f.count;
  }
  refusals += findings.dropped_refusals();
  warnings += findings.dropped() - findings.dropped_refusals();
  std::fprintf(out, "  health: final %s, degraded %.2f s, lost %.2f s", plv::health::to_string(health.final_state),
               health.degraded_s, health.lost_s);
  if (health.ever_lost) std::fprintf(out, ", first lost at t = %.3f s", ns_to_s(health.first_lost_t_ns));
  std::fprintf(out, "; %llu warnings, %llu refusals\n", static_cast<unsigned long long>(warnings),
               static_cast<unsigned long long>(refusals));
  const std::string lines = plv::health::format_console(findings, max_lines);
  if (!lines.empty()) std::fprintf(out, "%s%s", lines.c_str(), lines.back() == '\n' ? "" : "\n");
}

std::string reasons_text(const plv::health::PoseHealth& p) {
  std::string s;
  if (p.reason != HealthReason::kCount) s = plv::health::to_string(p.reason);
  for (int i = 0; i < static_cast<int>(HealthReason::kCount); ++i) {
    const auto r = static_cast<HealthReason>(i);
    if (r == p.reason || (p.reasons & plv::health::bit(r)) == 0) continue;
    if (!s.empty()) s += '|';
    s += plv::health::to_string(r);
  }
  return s;
}

bool write_health_csv(const std::string& path, const std::vector<plv::health::PoseHealth>& poses, std::string* error) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    if (error != nullptr) *error = "cannot write " + path + ": " + std::strerror(errno);
    return false;
  }
  std::fprintf(f, "t_ns,state,reason\n");
  for (const plv::health::PoseHealth& p : poses) {
    std::fprintf(f, "%lld,%s,%s\n", static_cast<long long>(p.t_ns), plv::health::to_string(p.state),
                 reasons_text(p).c_str());
  }
  if (std::fclose(f) != 0) {
    if (error != nullptr) *error = "cannot write " + path + ": " + std::strerror(errno);
    return false;
  }
  return true;
}

}  // namespace plv::app
