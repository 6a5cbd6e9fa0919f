// EuRoC sensor.yaml reader: the real file, the embedded copy, every error path naming file, line and
// reason, and a fuzz run (truncations, byte mutations, line shuffles) that must only ever produce a
// valid model or an error.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "common/temp_dir.hpp"
#include "plv/frontend/camera_yaml.hpp"

namespace {

using plv::CameraModel;
using plv::frontend::parse_camera_yaml;

// The dataset's cam0/sensor.yaml, verbatim (the V1_01 copy starts with "%YAML:1.0").
const char* kEuroc = R"(%YAML:1.0
# General sensor definitions.
sensor_type: camera
comment: VI-Sensor cam0 (MT9M034)

# Sensor extrinsics wrt. the body-frame.
T_BS:
  cols: 4
  rows: 4
  data: [0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975,
         0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768,
        -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949,
         0.0, 0.0, 0.0, 1.0]

# Camera specific definitions.
rate_hz: 20
resolution: [752, 480]
camera_model: pinhole
intrinsics: [458.654, 457.296, 367.215, 248.375] #fu, fv, cu, cv
distortion_model: radial-tangential
distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]
)";

void expect_euroc_values(const CameraModel& c) {
  EXPECT_EQ(c.width, 752);
  EXPECT_EQ(c.height, 480);
  EXPECT_DOUBLE_EQ(c.fx, 458.654);
  EXPECT_DOUBLE_EQ(c.fy, 457.296);
  EXPECT_DOUBLE_EQ(c.cx, 367.215);
  EXPECT_DOUBLE_EQ(c.cy, 248.375);
  EXPECT_EQ(c.distortion, plv::Distortion::kRadialTangential);
  EXPECT_DOUBLE_EQ(c.coeffs[0], -0.28340811);
  EXPECT_DOUBLE_EQ(c.coeffs[3], 1.76187114e-05);
  EXPECT_NEAR(c.R_I_C(0, 1), -0.999880929698, 1e-6);
  EXPECT_NEAR(c.R_I_C(1, 0), 0.999557249008, 1e-6);
  EXPECT_LT((c.R_I_C.transpose() * c.R_I_C - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(c.p_C_in_I.x(), -0.0216401454975, 1e-15);
  EXPECT_NEAR(c.p_C_in_I.y(), -0.064676986768, 1e-15);
  EXPECT_NEAR(c.p_C_in_I.z(), 0.00981073058949, 1e-15);
}

TEST(CameraYaml, ParsesEmbeddedEurocFile) {
  CameraModel c;
  std::string err;
  ASSERT_TRUE(parse_camera_yaml(kEuroc, "cam0.yaml", &c, &err)) << err;
  expect_euroc_values(c);
}

TEST(CameraYaml, ParsesCrlfLineEnds) {
  std::string crlf;
  for (const char* p = kEuroc; *p; ++p) {
    if (*p == '\n') crlf += '\r';
    crlf += *p;
  }
  CameraModel c;
  std::string err;
  ASSERT_TRUE(parse_camera_yaml(crlf, "crlf.yaml", &c, &err)) << err;
  expect_euroc_values(c);
}

TEST(CameraYaml, ParsesTheDatasetFiles) {
  for (const char* clip : {"MH_05_difficult_clip", "V1_01_easy_clip"}) {
    const std::string path = std::string(PLV_EUROC_DIR) + "/" + clip + "/mav0/cam0/sensor.yaml";
    if (!std::ifstream(path)) GTEST_SKIP() << "EuRoC data not found at " << path << " (../shared absent)";
    CameraModel c;
    std::string err;
    ASSERT_TRUE(plv::frontend::load_camera_yaml(path, &c, &err)) << err;
    expect_euroc_values(c);
  }
}

TEST(CameraYaml, EquidistantModel) {
  std::string s = kEuroc;
  s.replace(s.find("radial-tangential"), 17, "equidistant");
  CameraModel c;
  std::string err;
  ASSERT_TRUE(parse_camera_yaml(s, "fisheye.yaml", &c, &err)) << err;
  EXPECT_EQ(c.distortion, plv::Distortion::kEquidistant);
}

TEST(CameraYaml, MissingFileNamesIt) {
  CameraModel c;
  std::string err;
  EXPECT_FALSE(plv::frontend::load_camera_yaml("/nonexistent/sensor.yaml", &c, &err));
  EXPECT_NE(err.find("/nonexistent/sensor.yaml"), std::string::npos) << err;
}

struct BadCase {
  const char* what;
  const char* from;    // text replaced in kEuroc ...
  const char* to;      // ... by this
  const char* line;    // expected "name:LINE:" prefix
  const char* reason;  // expected substring
};

TEST(CameraYaml, ErrorsNameFileLineAndReason) {
  const BadCase cases[] = {
      {"missing intrinsics", "intrinsics: [458.654, 457.296, 367.215, 248.375] #fu, fv, cu, cv", "", "EOF",
       "missing key 'intrinsics'"},
      {"too few intrinsics", "[458.654, 457.296, 367.215, 248.375]", "[458.654, 457.296, 367.215]", "19",
       "must have 4 values, has 3"},
      {"bad number", "457.296", "45x.296", "19", "value 2 ('45x.296') is not a finite number"},
      {"infinite number", "457.296", "1e999", "19", "not a finite number"},
      {"negative focal", "458.654,", "-458.654,", "19", "focal lengths"},
      {"unknown distortion", "radial-tangential", "division", "20", "distortion_model 'division' is not supported"},
      {"not pinhole", "camera_model: pinhole", "camera_model: omni", "18", "only pinhole"},
      {"resolution", "[752, 480]", "[752.5, 480]", "17", "'resolution' must be two positive integers"},
      {"zero resolution", "[752, 480]", "[0, 480]", "17", "positive integers"},
      {"T_BS rows", "rows: 4", "rows: 3", "9", "'T_BS.rows' must be 4"},
      {"T_BS last row", "0.0, 0.0, 0.0, 1.0]", "0.0, 0.0, 0.5, 1.0]", "10", "last row"},
      {"T_BS not a rotation", "0.0148655429818, -0.999880929698", "0.5148655429818, -0.999880929698", "10",
       "not a rotation"},
      {"T_BS short", "0.0, 0.0, 0.0, 1.0]", "0.0, 0.0, 1.0]", "10", "must have 16 values, has 15"},
      {"unterminated list", "1.76187114e-05]", "1.76187114e-05", "22", "'[' list is not closed with ']'"},
      // yaml-cpp reads on into the list; it fails where "rate_hz: 20" cannot be a list item.
      {"list swallowing the next key", "0.0, 0.0, 0.0, 1.0]", "0.0, 0.0, 0.0, 1.0", "16", "not closed with ']'"},
      {"duplicate key", "rate_hz: 20", "rate_hz: 20\nresolution: [1, 1]", "18", "duplicate key 'resolution'"},
      // "rate_hz 20" continues as a plain scalar onto the next line, where yaml-cpp sees the error.
      {"no colon", "rate_hz: 20", "rate_hz 20", "17", "a missing ':'"},
      {"tab indentation", "  cols: 4", "\tcols: 4", "8", "tab in indentation"},
      {"nested list", "[752, 480]", "[[752, 480]]", "17", "'resolution' must be [width, height], found a list"},
      {"control character", "rate_hz: 20", "rate_hz: 2\x01", "16", "control character 0x01"},
      {"text for a list", "[458.654, 457.296, 367.215, 248.375]", "fast", "19",
       "'intrinsics' must be a [list] of 4 numbers, found 'fast'"},
      {"empty value", "[458.654, 457.296, 367.215, 248.375]", "", "19",
       "'intrinsics' must be a [list] of 4 numbers, found an empty value"},
      {"five distortion coefficients", "1.76187114e-05]", "1.76187114e-05, 0.1]", "21", "must have 4 values, has 5"},
      {"YAML infinity", "457.296", ".inf", "19", "value 2 ('.inf') is not a finite number"},
      {"nan", "457.296", "nan", "19", "value 2 ('nan') is not a finite number"},
      {"list in a list", "457.296", "[1]", "19", "value 2 (a list) is not a finite number"},
      {"item on its own line", "0.0, 0.0, 0.0, 1.0]", "0.0, 0.0, x, 1.0]", "13", "'T_BS.data' value 15 ('x')"},
      {"duplicate nested key", "  rows: 4", "  rows: 4\n  rows: 4", "10",
       "duplicate key 'T_BS.rows' (first on line 9)"},
      {"T_BS not a mapping", "T_BS:", "T_BS: 5\nT_BS_old:", "7", "'T_BS' must be a mapping of 'key: value', found '5'"},
      {"second document", "rate_hz: 20", "---\nrate_hz: 20", "16", "more YAML after the document"},
      {"mapping in a list", "[752, 480]", "[752, {a: 1}]", "17", "found ['752', a mapping]"},
      {"quoted '#' kept", "radial-tangential", "'radial-tangential # x'", "20",
       "distortion_model 'radial-tangential # x' is not supported"},
  };
  for (const BadCase& bc : cases) {
    std::string s = kEuroc;
    const std::size_t at = s.find(bc.from);
    ASSERT_NE(at, std::string::npos) << bc.what;
    s.replace(at, std::strlen(bc.from), bc.to);
    CameraModel c;
    c.width = 17;
    std::string err;
    EXPECT_FALSE(parse_camera_yaml(s, "cam.yaml", &c, &err)) << bc.what;
    EXPECT_EQ(err.rfind(std::string("cam.yaml:") + bc.line + ":", 0), 0u) << bc.what << ": " << err;
    EXPECT_NE(err.find(bc.reason), std::string::npos) << bc.what << ": " << err;
    EXPECT_EQ(c.width, 17) << bc.what << ": output must be untouched on failure";
  }
}

TEST(CameraYaml, ByteOrderMarkQuotesAndHashes) {
  CameraModel c;
  std::string err;
  ASSERT_TRUE(parse_camera_yaml(std::string("\xEF\xBB\xBF") + kEuroc, "bom.yaml", &c, &err)) << err;
  expect_euroc_values(c);
  std::string s = kEuroc;
  s.replace(s.find("camera_model: pinhole"), 21, "camera_model: \"pinhole\" # the only model, #1");
  s.replace(s.find("radial-tangential"), 17, "'radial-tangential'");
  ASSERT_TRUE(parse_camera_yaml(s, "quoted.yaml", &c, &err)) << err;
  expect_euroc_values(c);
}

TEST(CameraYaml, DirectoryAndUnreadableFilesAreNamedAsSuch) {
  const plv::test::TempDir tmp;
  CameraModel c;
  std::string err;
  EXPECT_FALSE(plv::frontend::load_camera_yaml(tmp.path(), &c, &err));
  EXPECT_EQ(err, tmp.path() + ": is a directory, not a YAML file");
  EXPECT_FALSE(plv::frontend::load_camera_yaml(tmp.file("none.yaml"), &c, &err));
  EXPECT_EQ(err, tmp.file("none.yaml") + ": cannot open: No such file or directory");
#ifndef PLV_UNDER_EMULATOR
  // Opens, but reading at offset 0 fails (EIO: address 0 is not mapped).
  EXPECT_FALSE(plv::frontend::load_camera_yaml("/proc/self/mem", &c, &err));
  EXPECT_EQ(err.rfind("/proc/self/mem: cannot read: ", 0), 0u) << err;
#endif
}

TEST(CameraYaml, EmptyOrNonMappingTextsAreErrors) {
  const std::string deep(5000, '[');
  for (const std::string& s : {std::string(), std::string("# only a comment\n"), std::string(","),
                               std::string("- a\n,"), std::string("just text"), std::string("[1, 2]"), deep}) {
    CameraModel c;
    std::string err;
    EXPECT_FALSE(parse_camera_yaml(s, "odd.yaml", &c, &err)) << s.substr(0, 20);
    EXPECT_EQ(err.rfind("odd.yaml:", 0), 0u) << err;
  }
}

// The values are the doubles nearest to the file's decimal digits, bit for bit (what the earlier
// hand-written reader gave: std::from_chars): read here from the raw text, independently of YAML.
std::vector<double> numbers_after(const std::string& text, const std::string& key) {
  std::vector<double> v;
  std::size_t at = text.find(key + ":");
  if (at == std::string::npos) return v;
  at = text.find('[', at);
  const std::size_t end = text.find(']', at);
  std::string inner = text.substr(at + 1, end - at - 1);
  for (char& ch : inner) {
    if (ch == ',' || ch == '\n' || ch == '\r') ch = ' ';
  }
  std::istringstream in(inner);
  std::string tok;
  while (in >> tok) v.push_back(std::strtod(tok.c_str(), nullptr));
  return v;
}

TEST(CameraYaml, DatasetValuesAreTheFileDigitsBitForBit) {
  for (const char* clip : {"MH_05_difficult_clip", "V1_01_easy_clip"}) {
    const std::string path = std::string(PLV_EUROC_DIR) + "/" + clip + "/mav0/cam0/sensor.yaml";
    std::ifstream f(path, std::ios::binary);
    if (!f) GTEST_SKIP() << "EuRoC data not found at " << path << " (../shared absent)";
    std::stringstream ss;
    ss << f.rdbuf();
    CameraModel c;
    std::string err;
    ASSERT_TRUE(plv::frontend::load_camera_yaml(path, &c, &err)) << err;
    const std::vector<double> k = numbers_after(ss.str(), "intrinsics");
    const std::vector<double> d = numbers_after(ss.str(), "distortion_coefficients");
    const std::vector<double> t = numbers_after(ss.str(), "data");
    ASSERT_EQ(k.size(), 4u);
    ASSERT_EQ(d.size(), 4u);
    ASSERT_EQ(t.size(), 16u);
    EXPECT_EQ(c.fx, k[0]);
    EXPECT_EQ(c.fy, k[1]);
    EXPECT_EQ(c.cx, k[2]);
    EXPECT_EQ(c.cy, k[3]);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(c.coeffs[i], d[static_cast<std::size_t>(i)]) << i;
    EXPECT_EQ(c.p_C_in_I.x(), t[3]);
    EXPECT_EQ(c.p_C_in_I.y(), t[7]);
    EXPECT_EQ(c.p_C_in_I.z(), t[11]);
  }
}

// A successful parse must always give a usable model.
void expect_sane(const CameraModel& c) {
  EXPECT_GT(c.width, 0);
  EXPECT_GT(c.height, 0);
  EXPECT_GT(c.fx, 0.0);
  EXPECT_GT(c.fy, 0.0);
  EXPECT_TRUE(std::isfinite(c.cx) && std::isfinite(c.cy));
  EXPECT_LT((c.R_I_C.transpose() * c.R_I_C - Eigen::Matrix3d::Identity()).norm(), 1e-9);
  EXPECT_TRUE(c.p_C_in_I.allFinite());
}

TEST(CameraYaml, FuzzTruncationsGiveErrorsNotCrashes) {
  const std::string full = kEuroc;
  int ok = 0;
  for (std::size_t n = 0; n < full.size(); ++n) {
    CameraModel c;
    std::string err;
    if (parse_camera_yaml(full.substr(0, n), "cut.yaml", &c, &err)) {
      ++ok;
      expect_sane(c);
    } else {
      EXPECT_EQ(err.rfind("cut.yaml:", 0), 0u) << err;
    }
  }
  // Every cut loses a key or leaves the last list open, except the one that drops only the final
  // newline.
  EXPECT_EQ(ok, 1);
}

TEST(CameraYaml, FuzzMutationsGiveErrorsNotCrashes) {
  const std::string full = kEuroc;
  std::mt19937 rng(12345);
  const std::string alphabet = std::string("[]{}:,#-.+eE0123456789 \t\r\n%abc") + '\0' + "\x7f\xff";
  int failures = 0;
  for (int it = 0; it < 20000; ++it) {
    std::string s = full;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t pos = rng() % s.size();
      switch (rng() % 4) {
        case 0: s[pos] = alphabet[rng() % alphabet.size()]; break;                  // replace
        case 1: s.insert(pos, 1, alphabet[rng() % alphabet.size()]); break;         // insert
        case 2: s.erase(pos, 1 + rng() % 8); break;                                 // delete
        default: s.insert(pos, s.substr(rng() % s.size(), 1 + rng() % 20)); break;  // duplicate a piece
      }
      if (s.empty()) s = "x";
    }
    CameraModel c;
    std::string err;
    if (parse_camera_yaml(s, "fuzz.yaml", &c, &err)) {
      expect_sane(c);
    } else {
      ++failures;
      EXPECT_EQ(err.rfind("fuzz.yaml:", 0), 0u) << err;
    }
  }
  EXPECT_GT(failures, 5000);  // most mutations must be caught
}

TEST(CameraYaml, FuzzRandomBytes) {
  std::mt19937 rng(777);
  for (int it = 0; it < 2000; ++it) {
    std::string s(rng() % 300, ' ');
    for (char& ch : s) ch = static_cast<char>(rng() % 256);
    CameraModel c;
    std::string err;
    EXPECT_FALSE(parse_camera_yaml(s, "noise.yaml", &c, &err));
    EXPECT_FALSE(err.empty());
  }
}

}  // namespace
