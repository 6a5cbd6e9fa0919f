#pragma once
// What every program's summary.json writer shares (nlohmann-json, keys in insertion order): numbers at
// the 6 significant digits the files have always had, null for what is not finite, and the file write.
#include <nlohmann/json.hpp>
#include <string>

namespace plv::app {

using Json = nlohmann::ordered_json;

/// v rounded to 6 significant digits (printf %.6g: the figures are measurements, more digits are
/// noise and make files hard to compare); null if v is not finite.
Json json_number(double v);

/// A time in seconds on the data's clock (a stamp, e.g. first_lost_t_s), not rounded: a EuRoC stamp is
/// about 1.4e9 s, which 6 digits would round to 1000 s; null if not finite.
Json json_time_s(double t_s);

/// Writes j (2-space indent, a final newline) to path. False with *error naming the file.
bool write_json_file(const std::string& path, const Json& j, std::string* error);

}  // namespace plv::app
