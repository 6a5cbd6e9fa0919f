#pragma once
// TUM trajectory files: one pose per line, "timestamp tx ty tz qx qy qz qw" (timestamp in seconds;
// '#' starts a comment line), as evo and the TUM benchmark tools read them.
#include <string>

#include "plv/eval/trajectory.hpp"

namespace plv::eval {

/// Parse TUM text. On error returns false with "<name>:<line>: <reason>" in *error. Rejects
/// non-numeric or missing fields, non-finite values, quaternions far from unit norm (|q| outside
/// [0.9, 1.1]; others are normalised) and timestamps that do not increase.
bool parse_tum(const std::string& text, const std::string& name, Trajectory& out, std::string* error);

/// Read a TUM file (errors as parse_tum, or "cannot read <path>").
bool read_tum(const std::string& path, Trajectory& out, std::string* error);

/// One line (no newline) with nanosecond resolution.
std::string format_tum_line(const StampedPose& p);

/// Write a TUM file; false with a reason if it cannot be written.
bool write_tum(const std::string& path, const Trajectory& t, std::string* error);

}  // namespace plv::eval
