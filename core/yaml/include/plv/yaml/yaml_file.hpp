#pragma once
// One YAML file read with yaml-cpp, for the project's small configuration and calibration files
// (EuRoC / Kalibr sensor.yaml and body.yaml, camchain-style camera files, plv_live's config). What the
// readers share: reading the file (a directory, a missing or unreadable file each get their own
// message), checks yaml-cpp does not make, and "name:line: reason" messages from yaml-cpp's marks.
// No function here throws; every yaml-cpp exception becomes an error message.
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <string>
#include <string_view>

namespace plv::yaml {

/// Largest text accepted (1 MiB). The files read this way are 0.5-2 KB (EuRoC's sensor.yaml is about
/// 1 KB); 1 MiB is 500x that and bounds the parser's time and memory when a wrong file (an image, a
/// log) is given.
inline constexpr std::size_t kMaxTextBytes = std::size_t{1} << 20;

/// Reads a whole file. Errors: "<path>: cannot open: <strerror>", "<path>: is a directory, not a YAML
/// file", "<path>: cannot read: <strerror>", "<path>: larger than 1 MiB, not a YAML file of this kind".
bool read_text_file(const std::string& path, std::string* text, std::string* error);

/// Parses `text` (from `name`, used in messages) as one YAML document into *root: a mapping, a
/// sequence, a scalar, or Null when the text holds no document (empty, or comments only). Checks
/// besides yaml-cpp's own syntax checks: the size limit above; no control character other than TAB,
/// CR and LF (yaml-cpp would keep them inside scalars); exactly one document. A UTF-8 byte-order mark
/// is skipped (by yaml-cpp). Errors are "name:line: reason" (line 1-based, yaml-cpp's column added);
/// a syntax error on a line indented with a tab says so (YAML indents with spaces only).
bool parse_document(std::string_view text, std::string_view name, YAML::Node* root, std::string* error);

/// 1-based line of a node in its text; 0 when it has none (an undefined node).
int line_of(const YAML::Node& node);

/// Line of map[key] for messages about that value: the value's own line, or the key's when the
/// value is empty ("key:" with nothing after it: yaml-cpp marks such a null at the next token).
/// 0 when the key is absent.
int line_of_value(const YAML::Node& map, const std::string& key);

/// What a node is, for "expected X, found Y" messages: "nothing", "an empty value", "a list",
/// "a mapping", or the scalar in quotes (cut to 40 characters).
std::string describe(const YAML::Node& node);

/// Checks that `map` is a mapping whose keys are distinct scalars (yaml-cpp keeps duplicates and
/// returns the first). `path` names the mapping in messages ("" for the root, else e.g. "T_BS").
/// Error: "name:line: duplicate key 'T_BS.data' (first on line N)" or "name:line: key of
/// 'T_BS' is not a plain name".
bool check_mapping(const YAML::Node& map, std::string_view path, std::string_view name, std::string* error);

/// The scalar's text as a finite double, read exactly as std::from_chars reads it (round to nearest;
/// one leading '+' allowed; nothing else around the number). False for anything else: text, YAML's
/// ".inf"/".nan", "inf", "nan", out of range.
bool to_finite_double(const std::string& text, double* value);

/// A list of exactly n finite numbers (to_finite_double each) from `v`, the value of a key whose line is
/// `key_line`; `path` names it in messages ("intrinsics", "cam0.T_cam_imu row 1"). On failure returns
/// false with *line (0 when the key is missing) and *reason ("missing key 'x'", "'x' must be a [list] of
/// 4 numbers, found ...", "'x' must have 4 values, has 3", "'x' value 2 ('a') is not a finite number").
bool finite_numbers(const YAML::Node& v, int key_line, const std::string& path, std::size_t n, double* out, int* line,
                    std::string* reason);

/// The scalar's text as an int (decimal, optional '-'); false for anything else.
bool to_int(const std::string& text, int* value);

}  // namespace plv::yaml
