#include "plv/app/init_summary.hpp"

namespace plv::app {

Json init_summary_json(const InitSummary& s) {
  Json j;
  j["requested"] = s.requested;
  j["mode"] = s.mode.empty() ? Json(nullptr) : Json(s.mode);
  j["t_s"] = s.t_s >= 0 ? json_number(s.t_s) : Json(nullptr);
  j["attempts"] = s.attempts;
  Json r = Json::object();
  for (const auto& [reason, n] : s.refusals) r[reason] = n;
  j["refusals"] = r;
  j["resets"] = s.resets;
  j["reinit_s"] = json_number(s.reinit_s);
  j["recovered"] = s.recovered;
  if (s.have_errors) {
    Json e;
    e["gravity_error_deg"] = json_number(s.gravity_error_deg);
    e["speed_error_m_s"] = json_number(s.speed_error_m_s);
    e["scale_error_pct"] = json_number(s.scale_error_pct);
    j["at_init_vs_ground_truth"] = e;
  }
  return j;
}

}  // namespace plv::app
