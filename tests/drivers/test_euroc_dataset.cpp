// The ASL CSV and YAML readers of plv::drivers_euroc: valid files (CRLF or LF, comments) parse; every
// bad row is dropped and counted with "<file>:<line>: <reason>"; gaps are counted; random corruption
// never crashes a parser and never lets a non-finite value through.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "common/temp_dir.hpp"
#include "plv/drivers/euroc/dataset.hpp"
#include "plv/drivers/euroc/sensor_yaml.hpp"
#include "plv/frontend/estimator_adapter.hpp"

namespace plv::drivers::euroc {
namespace {

std::string write_file(const plv::test::TempDir& dir, const std::string& name, const std::string& text) {
  const std::string path = dir.file(name);
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

const char* kGt =
    "#timestamp,p_x,p_y,p_z,q_w,q_x,q_y,q_z,v_x,v_y,v_z,b_w_x,b_w_y,b_w_z,b_a_x,b_a_y,b_a_z\r\n"
    "1000,1,2,3,1,0,0,0,0.5,0,0,0.1,0.2,0.3,0.01,0.02,0.03\r\n"
    "2000,1.5,2,3,1,0,0,0,0.5,0,0,0.1,0.2,0.3,0.01,0.02,0.03\r\n";
const char* kImu = "#timestamp,w_x,w_y,w_z,a_x,a_y,a_z\n1000,0.1,0.2,0.3,0,0,9.8\n1005,0.1,0.2,0.3,0,0,9.8\n";

TEST(EurocCsv, ValidFilesParse) {
  const plv::test::TempDir tmp;
  std::vector<GroundTruthState> gt;
  std::string err;
  ReadLog log;
  ASSERT_TRUE(read_groundtruth(write_file(tmp, "plv_gt.csv", kGt), &gt, &log, &err)) << err;
  ASSERT_EQ(gt.size(), 2u);
  EXPECT_EQ(gt[1].t_ns, 2000);
  EXPECT_DOUBLE_EQ(gt[1].p_I_in_G.x(), 1.5);
  EXPECT_DOUBLE_EQ(gt[0].v_I_in_G.x(), 0.5);
  EXPECT_DOUBLE_EQ(gt[0].b_g.z(), 0.3);
  EXPECT_DOUBLE_EQ(gt[0].b_a.y(), 0.02);
  std::vector<plv::platform::ImuSample> imu;
  ASSERT_TRUE(read_imu(write_file(tmp, "plv_imu.csv", kImu), 200.0, &imu, &log, &err)) << err;
  ASSERT_EQ(imu.size(), 2u);
  EXPECT_DOUBLE_EQ(imu[0].gyro_rad_s[1], 0.2);
  EXPECT_DOUBLE_EQ(imu[1].accel_m_s2[2], 9.8);
  EXPECT_EQ(csv_line(imu[1]), 3);
  const std::string cam0 = tmp.file("plv_cam0");
  write_file(tmp, "plv_cam0/data.csv", "#timestamp [ns],filename\r\n1000,1000.png\r\n2000,2000.png\r\n");
  std::vector<ImageEntry> images;
  ASSERT_TRUE(read_image_list(cam0, &images, &log, &err)) << err;
  ASSERT_EQ(images.size(), 2u);
  EXPECT_EQ(images[1].path, cam0 + "/data/2000.png");
  EXPECT_EQ(log.dropped_rows, 0u);
  EXPECT_EQ(log.gaps, 0u);
}

TEST(EurocCsv, InterpolationUsesTheEvalPoseAndLinearRest) {
  const plv::test::TempDir tmp;
  std::vector<GroundTruthState> gt;
  ReadLog log;
  std::string err;
  ASSERT_TRUE(read_groundtruth(write_file(tmp, "plv_gt_i.csv", kGt), &gt, &log, &err)) << err;
  GroundTruthState g;
  ASSERT_TRUE(interpolate_state(gt, 1500, kMaxGroundTruthGapNs, &g));
  EXPECT_DOUBLE_EQ(g.p_I_in_G.x(), 1.25);
  EXPECT_DOUBLE_EQ(g.b_a.z(), 0.03);
  EXPECT_FALSE(interpolate_state(gt, 999, kMaxGroundTruthGapNs, &g));
  EXPECT_FALSE(interpolate_state(gt, 1500, 500, &g));  // samples 1000 ns apart: over the allowed gap
}

TEST(EurocCsv, BadRowsAreCountedDropsNamingFileAndLine) {
  const plv::test::TempDir tmp;
  std::string err;
  ReadLog log;
  std::vector<GroundTruthState> gt;
  const std::string bad_gt =
      write_file(tmp, "plv_bad_gt.csv", "#header\n1000,1,2,3,1,0,0,0\n2000,1,x,3,1,0,0,0\n3000,1,2,nan,1,0,0,0\n");
  ASSERT_TRUE(read_groundtruth(bad_gt, &gt, &log, &err)) << err;
  EXPECT_EQ(gt.size(), 1u);
  EXPECT_EQ(log.dropped_rows, 2u);
  ASSERT_EQ(log.messages.size(), 2u);
  EXPECT_EQ(log.messages[0], bad_gt + ":3: field 3 is not a finite number");
  EXPECT_EQ(log.messages[1], bad_gt + ":4: field 4 is not a finite number");

  log = ReadLog{};
  std::vector<plv::platform::ImuSample> imu;
  const std::string imu_path = write_file(tmp, "plv_bad_imu.csv",
                                          "1000,0,0,0,0,0,9.8\n1005,0.1,0.2\n1010,0,0,inf,0,0,9.8\n1008,0,0,0,0,0,9.8\n"
                                          "1015,0,0,0,0,0,9.8\n1015,0,0,0,0,0,9.8\n");
  ASSERT_TRUE(read_imu(imu_path, 200.0, &imu, &log, &err)) << err;
  EXPECT_EQ(imu.size(), 3u);  // 1000, 1008, 1015
  EXPECT_EQ(log.dropped_rows, 3u);
  ASSERT_EQ(log.messages.size(), 3u);
  EXPECT_EQ(log.messages[0], imu_path + ":2: expected timestamp, w xyz, a xyz");
  EXPECT_EQ(log.messages[1], imu_path + ":3: non-numeric or non-finite field");
  EXPECT_EQ(log.messages[2], imu_path + ":6: timestamp not increasing (out-of-order row)");

  std::vector<ImageEntry> images;
  log = ReadLog{};
  const std::string cam0 = tmp.file("plv_cam0_bad");
  write_file(tmp, "plv_cam0_bad/data.csv", "1000,1000.png\n2000\n3000,3000.png\n2500,2500.png\n");
  ASSERT_TRUE(read_image_list(cam0, &images, &log, &err)) << err;
  EXPECT_EQ(images.size(), 2u);
  EXPECT_EQ(log.dropped_rows, 2u);
  EXPECT_EQ(log.messages[0], cam0 + "/data.csv:2: expected 'timestamp,filename'");
  EXPECT_EQ(log.messages[1], cam0 + "/data.csv:4: timestamp not increasing");
}

TEST(EurocCsv, MissingOrEmptyFilesFail) {
  const plv::test::TempDir tmp;
  std::string err;
  std::vector<plv::platform::ImuSample> imu;
  ReadLog log;
  EXPECT_FALSE(read_imu("/nonexistent/imu.csv", 200.0, &imu, &log, &err));
  EXPECT_EQ(err, "/nonexistent/imu.csv: cannot open");
  const std::string only_bad = write_file(tmp, "plv_only_bad.csv", "#h\nfoo\n");
  EXPECT_FALSE(read_imu(only_bad, 200.0, &imu, &log, &err));
  EXPECT_EQ(err, only_bad + ": no valid IMU rows");
  EurocSequence seq;
  EXPECT_FALSE(seq.load("/nonexistent", &err));
  EXPECT_NE(err.find("/nonexistent/cam0/sensor.yaml"), std::string::npos) << err;
}

TEST(EurocCsv, GapsAreCounted) {
  const plv::test::TempDir tmp;
  std::string err;
  ReadLog log;
  std::vector<ImageEntry> images;
  const std::string cam0 = tmp.file("plv_cam0_gap");
  // 50 ms period; 200 -> 350 ms misses two frames.
  write_file(tmp, "plv_cam0_gap/data.csv",
             "0,a.png\n50000000,b.png\n100000000,c.png\n150000000,d.png\n"
             "200000000,e.png\n350000000,f.png\n400000000,g.png\n");
  ASSERT_TRUE(read_image_list(cam0, &images, &log, &err)) << err;
  EXPECT_EQ(log.gaps, 1u);
  EXPECT_EQ(log.missing_frames, 2u);
  EXPECT_EQ(log.messages.at(0), cam0 + "/data.csv:6: gap of 150 ms before this frame (about 2 missing frames)");

  log = ReadLog{};
  std::vector<plv::platform::ImuSample> imu;
  const std::string p = write_file(tmp, "plv_imu_gap.csv",
                                   "0,0,0,0,0,0,9.8\n5000000,0,0,0,0,0,9.8\n"
                                   "10000000,0,0,0,0,0,9.8\n40000000,0,0,0,0,0,9.8\n");
  ASSERT_TRUE(read_imu(p, 200.0, &imu, &log, &err)) << err;
  EXPECT_EQ(imu.size(), 4u);
  EXPECT_EQ(log.gaps, 1u);
  EXPECT_EQ(log.messages.at(0), p + ":4: IMU gap of 30 ms before this sample");
}

TEST(EurocYaml, ImuAndBody) {
  const char* kYaml =
      "%YAML:1.0\n#c\nsensor_type: imu\ncomment: VI-Sensor IMU (ADIS16448)\n\nT_BS:\n  cols: 4\n  rows: 4\n"
      "  data: [1.0, 0.0, 0.0, 0.5,\n         0.0, 1.0, 0.0, 0.0,\n         0.0, 0.0, 1.0, 0.0,\n"
      "         0.0, 0.0, 0.0, 1.0]\nrate_hz: 200\n\n"
      "gyroscope_noise_density: 1.6968e-04     # [ rad / s / sqrt(Hz) ]\ngyroscope_random_walk: 1.9393e-05\n"
      "accelerometer_noise_density: 2.0000e-3\naccelerometer_random_walk: 3.0000e-3\n";
  ImuCalibration c;
  std::string err;
  ASSERT_TRUE(parse_imu_yaml(kYaml, "imu.yaml", &c, &err)) << err;
  EXPECT_DOUBLE_EQ(c.gyro_noise_density, 1.6968e-04);
  EXPECT_DOUBLE_EQ(c.gyro_random_walk, 1.9393e-05);
  EXPECT_DOUBLE_EQ(c.accel_noise_density, 2.0e-3);
  EXPECT_DOUBLE_EQ(c.accel_random_walk, 3.0e-3);
  EXPECT_DOUBLE_EQ(c.rate_hz, 200.0);
  EXPECT_DOUBLE_EQ(c.T_B_S(0, 3), 0.5);

  std::string bad = kYaml;
  bad.replace(bad.find("2.0000e-3"), 9, "nan");
  EXPECT_FALSE(parse_imu_yaml(bad, "imu.yaml", &c, &err));
  EXPECT_EQ(err, "imu.yaml:17: 'accelerometer_noise_density' must be a positive number, found 'nan'");
  bad = kYaml;
  bad.replace(bad.find("rate_hz: 200"), 12, "");
  EXPECT_FALSE(parse_imu_yaml(bad, "imu.yaml", &c, &err));
  EXPECT_EQ(err, "imu.yaml: missing key 'rate_hz'");
  bad = kYaml;
  bad.replace(bad.find(" 1.0]"), 5, " 1.0");
  EXPECT_FALSE(parse_imu_yaml(bad, "imu.yaml", &c, &err));
  // yaml-cpp reads on into the open list and fails where "rate_hz: 200" cannot be an item.
  EXPECT_EQ(err, "imu.yaml:13: a '[' list is not closed with ']' (end of sequence flow not found) (column 8)");

  BodyInfo b;
  ASSERT_TRUE(parse_body_yaml("%YAML:1.0\ncomment: Asctec Firefly MAV\n", "body.yaml", &b, &err)) << err;
  EXPECT_EQ(b.comment, "Asctec Firefly MAV");
  EXPECT_FALSE(parse_body_yaml("comment\n", "body.yaml", &b, &err));
  EXPECT_EQ(err, "body.yaml:1: the file must be a mapping of 'key: value', found 'comment'");
}

const char* kImuYaml =
    "%YAML:1.0\n#c\nsensor_type: imu\ncomment: VI-Sensor IMU (ADIS16448)\n\nT_BS:\n  cols: 4\n  rows: 4\n"
    "  data: [1.0, 0.0, 0.0, 0.5,\n         0.0, 1.0, 0.0, 0.0,\n         0.0, 0.0, 1.0, 0.0,\n"
    "         0.0, 0.0, 0.0, 1.0]\nrate_hz: 200\n\n"
    "gyroscope_noise_density: 1.6968e-04     # [ rad / s / sqrt(Hz) ]\ngyroscope_random_walk: 1.9393e-05\n"
    "accelerometer_noise_density: 2.0000e-3\naccelerometer_random_walk: 3.0000e-3\n";

TEST(EurocYaml, ImuErrorsNameLineAndWhatWasFound) {
  struct Case {
    const char* from;
    const char* to;
    const char* expect;
  };
  const Case cases[] = {
      {"rate_hz: 200", "rate_hz: fast", "imu.yaml:13: 'rate_hz' must be a positive number, found 'fast'"},
      {"rate_hz: 200", "rate_hz: [200]", "imu.yaml:13: 'rate_hz' must be a positive number, found a list"},
      {"rate_hz: 200", "rate_hz: -200", "imu.yaml:13: 'rate_hz' must be a positive number, found '-200'"},
      {"rate_hz: 200", "rate_hz: .inf", "imu.yaml:13: 'rate_hz' must be a positive number, found '.inf'"},
      {"rate_hz: 200", "rate_hz:", "imu.yaml:13: 'rate_hz' must be a positive number, found an empty value"},
      {"rate_hz: 200", "rate_hz: 200\nrate_hz: 100", "imu.yaml:14: duplicate key 'rate_hz' (first on line 13)"},
      {" 1.0]", " 1.0, 0.0]", "imu.yaml:9: T_BS.data: expected 16 numbers, found a list of 17"},
      {" 1.0]", "]", "imu.yaml:9: T_BS.data: expected 16 numbers, found a list of 15"},
      {"0.0, 0.0, 1.0, 0.0,", "0.0, 0.0, nan, 0.0,", "imu.yaml:11: T_BS.data: value 11 is not a finite number ('nan')"},
      {"  rows: 4", "  rows: 3", "imu.yaml:8: T_BS.rows: expected 4, found '3'"},
      {"  rows: 4", "  rows:", "imu.yaml:8: T_BS.rows: expected 4, found an empty value"},
      {"  cols: 4", "  cols: 4\n  cols: 4", "imu.yaml:8: duplicate key 'T_BS.cols' (first on line 7)"},
      {"1.0, 0.0, 0.0, 0.5,", "2.0, 0.0, 0.0, 0.5,", "imu.yaml:9: T_BS is not a rigid transform"},
      {"rate_hz: 200", "rate_hz: 2\x01", "imu.yaml:13: control character 0x01"},
      {"rate_hz: 200", "---\nrate_hz: 200", "imu.yaml:13: more YAML after the document"},
  };
  for (const Case& k : cases) {
    std::string s = kImuYaml;
    ASSERT_NE(s.find(k.from), std::string::npos) << k.from;
    s.replace(s.find(k.from), std::strlen(k.from), k.to);
    ImuCalibration c;
    c.rate_hz = -1.0;
    std::string err;
    EXPECT_FALSE(parse_imu_yaml(s, "imu.yaml", &c, &err)) << k.to;
    EXPECT_EQ(err.rfind(k.expect, 0), 0u) << "got: " << err << "\nexpected: " << k.expect;
    EXPECT_EQ(c.rate_hz, -1.0) << "output must be untouched on failure";
  }
}

TEST(EurocYaml, ByteOrderMarkQuotesDirectoriesAndEmptyFiles) {
  ImuCalibration c;
  std::string err;
  ASSERT_TRUE(parse_imu_yaml(std::string("\xEF\xBB\xBF") + kImuYaml, "bom.yaml", &c, &err)) << err;
  EXPECT_DOUBLE_EQ(c.T_B_S(0, 3), 0.5);
  BodyInfo b;
  ASSERT_TRUE(
      parse_body_yaml("\xEF\xBB\xBF"
                      "comment: \"rig #2: left camera\"  # the '#' inside quotes stays\n",
                      "b.yaml", &b, &err))
      << err;
  EXPECT_EQ(b.comment, "rig #2: left camera");
  ASSERT_TRUE(parse_body_yaml("", "empty.yaml", &b, &err)) << err;  // EuRoC's body.yaml is optional text
  EXPECT_EQ(b.comment, "");
  EXPECT_FALSE(parse_body_yaml("comment: [a, b]\n", "b.yaml", &b, &err));
  EXPECT_EQ(err, "b.yaml:1: 'comment' must be text, found a list");
  EXPECT_FALSE(parse_imu_yaml("", "imu.yaml", &c, &err));
  EXPECT_EQ(err, "imu.yaml: no 'key: value' content (empty file?)");
  EXPECT_FALSE(parse_imu_yaml(",", "imu.yaml", &c, &err));  // yaml-cpp's LoadAll would never return
  EXPECT_EQ(err.rfind("imu.yaml:1: ", 0), 0u) << err;

  const plv::test::TempDir tmp;
  EXPECT_FALSE(load_imu_yaml(tmp.path(), &c, &err));
  EXPECT_EQ(err, tmp.path() + ": is a directory, not a YAML file");
  EXPECT_FALSE(load_body_yaml(tmp.path(), &b, &err));
  EXPECT_EQ(err, tmp.path() + ": is a directory, not a YAML file");
  EXPECT_FALSE(load_imu_yaml(tmp.file("none.yaml"), &c, &err));
  EXPECT_EQ(err, tmp.file("none.yaml") + ": cannot open: No such file or directory");
  // A sequence folder whose imu0/sensor.yaml is a directory says so (not "missing key").
  std::filesystem::create_directories(tmp.file("mav0/imu0/sensor.yaml"));
  write_file(
      tmp, "mav0/cam0/sensor.yaml",
      "resolution: [32, 24]\nintrinsics: [30.0, 30.0, 16.0, 12.0]\ndistortion_model: radtan\n"
      "distortion_coefficients: [0, 0, 0, 0]\nT_BS:\n  data: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n");
  EurocSequence seq;
  EXPECT_FALSE(seq.load(tmp.file("mav0"), &err));
  EXPECT_NE(err.find("imu0/sensor.yaml: is a directory"), std::string::npos) << err;
}

// The shared clips' imu0 values are the doubles nearest to the file's digits, bit for bit (what the
// earlier hand-written reader gave: std::from_chars), read here from the raw text.
TEST(EurocYaml, DatasetImuValuesAreTheFileDigitsBitForBit) {
  for (const char* clip : {"MH_05_difficult_clip", "V1_01_easy_clip"}) {
    const std::string path = std::string(PLV_EUROC_DIR) + "/" + clip + "/mav0/imu0/sensor.yaml";
    std::ifstream f(path, std::ios::binary);
    if (!f) GTEST_SKIP() << "EuRoC data not found at " << path << " (../shared absent)";
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string text = ss.str();
    const auto value_of = [&](const std::string& key) {
      const std::size_t at = text.find("\n" + key + ":");
      EXPECT_NE(at, std::string::npos) << key;
      return at == std::string::npos ? 0.0 : std::strtod(text.c_str() + at + key.size() + 2, nullptr);
    };
    ImuCalibration c;
    std::string err;
    ASSERT_TRUE(load_imu_yaml(path, &c, &err)) << err;
    EXPECT_EQ(c.gyro_noise_density, value_of("gyroscope_noise_density"));
    EXPECT_EQ(c.gyro_random_walk, value_of("gyroscope_random_walk"));
    EXPECT_EQ(c.accel_noise_density, value_of("accelerometer_noise_density"));
    EXPECT_EQ(c.accel_random_walk, value_of("accelerometer_random_walk"));
    EXPECT_EQ(c.rate_hz, value_of("rate_hz"));
    EXPECT_EQ(c.T_B_S, Eigen::Matrix4d::Identity());
  }
}

// Fuzz-style: random byte flips and truncations of valid files.
template <typename Parse>
int fuzz(const std::string& good, std::uint64_t seed, Parse&& parse) {
  std::mt19937_64 rng(seed);
  int failures = 0;
  for (int k = 0; k < 400; ++k) {
    std::string s = good;
    for (int e = 0; e < 3; ++e) {
      const std::size_t pos = rng() % (s.size() + 1);
      if (rng() % 2 == 0 && pos < s.size()) {
        s[pos] = static_cast<char>(rng() % 256);
      } else if (rng() % 4 == 0) {
        s.insert(pos, rng() % 2 ? "nan" : ",");
      } else {
        s.resize(pos);
      }
    }
    if (!parse(s)) ++failures;
  }
  return failures;
}

TEST(EurocFuzz, CsvReadersNeverCrashNorPassNonFinite) {
  const plv::test::TempDir tmp;
  const std::string path = tmp.file("plv_fuzz.csv");
  std::uint64_t drops = 0;
  fuzz(kGt, 7, [&](const std::string& s) {
    write_file(tmp, "plv_fuzz.csv", s);
    std::vector<GroundTruthState> gt;
    ReadLog log;
    std::string err;
    const bool ok = read_groundtruth(path, &gt, &log, &err);
    drops += log.dropped_rows;
    for (const std::string& m : log.messages) EXPECT_EQ(m.rfind(path + ":", 0), 0u) << m;
    for (std::size_t i = 0; i < gt.size(); ++i) {
      EXPECT_TRUE(gt[i].p_I_in_G.allFinite() && gt[i].b_a.allFinite());
      EXPECT_NEAR(gt[i].q_G_I.norm(), 1.0, 1e-12);
      if (i > 0) {
        EXPECT_GT(gt[i].t_ns, gt[i - 1].t_ns);
      }
    }
    return ok;
  });
  EXPECT_GT(drops, 100u);
  fuzz(kImu, 8, [&](const std::string& s) {
    write_file(tmp, "plv_fuzz.csv", s);
    std::vector<plv::platform::ImuSample> imu;
    ReadLog log;
    std::string err;
    const bool ok = read_imu(path, 200.0, &imu, &log, &err);
    for (std::size_t i = 0; i < imu.size(); ++i) {
      const plv::ImuSample e = plv::frontend::to_estimator(imu[i]);
      EXPECT_TRUE(e.gyro_rad_s.allFinite() && e.accel_m_s2.allFinite());
      if (i > 0) {
        EXPECT_GT(imu[i].t_ns, imu[i - 1].t_ns);
      }
    }
    return ok;
  });
}

TEST(EurocFuzz, ImuYamlNeverCrashes) {
  const std::string good =
      "%YAML:1.0\nT_BS:\n  cols: 4\n  data: [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0,\n   0.0, 0.0, 1.0, 0.0, 0.0, "
      "0.0, 0.0, 1.0]\nrate_hz: 200\ngyroscope_noise_density: 1.6968e-04\ngyroscope_random_walk: 1.9393e-05\n"
      "accelerometer_noise_density: 2.0000e-3\naccelerometer_random_walk: 3.0000e-3\n";
  const int failures = fuzz(good, 9, [&](const std::string& s) {
    ImuCalibration c;
    std::string err;
    const bool ok = parse_imu_yaml(s, "f.yaml", &c, &err);
    if (!ok) {
      EXPECT_EQ(err.rfind("f.yaml", 0), 0u) << err;
    } else {
      EXPECT_TRUE(c.T_B_S.allFinite() && std::isfinite(c.gyro_noise_density) && c.rate_hz > 0.0);
    }
    return ok;
  });
  EXPECT_GT(failures, 100);
  fuzz(kImuYaml, 10, [&](const std::string& s) {
    ImuCalibration c;
    BodyInfo b;
    std::string err;
    const bool ok = parse_imu_yaml(s, "g.yaml", &c, &err);
    if (!ok) {
      EXPECT_EQ(err.rfind("g.yaml", 0), 0u) << err;
    }
    if (!parse_body_yaml(s, "b.yaml", &b, &err)) {
      EXPECT_EQ(err.rfind("b.yaml", 0), 0u) << err;
    }
    return ok;
  });
}

}  // namespace
}  // namespace plv::drivers::euroc
