// Whole sequences: the folder layout and file formats of EuRoC, determinism, and configuration errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/temp_dir.hpp"
#include "plv/render/sequence.hpp"

namespace plv::render {
namespace fs = std::filesystem;
namespace {

/// `name` inside the test's own folder (plv::test::TempDir, removed however the test ends).
fs::path temp_dir(const plv::test::TempDir& tmp, const std::string& name) { return fs::path(tmp.file(name)); }

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::vector<std::string> lines(const std::string& text, bool crlf) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t e = text.find('\n', pos);
    EXPECT_NE(e, std::string::npos) << "last line not terminated";
    if (e == std::string::npos) break;
    std::string l = text.substr(pos, e - pos);
    if (crlf) {
      EXPECT_TRUE(!l.empty() && l.back() == '\r') << "line without CR: " << l;
      if (!l.empty() && l.back() == '\r') l.pop_back();
    } else {
      EXPECT_EQ(l.find('\r'), std::string::npos);
    }
    out.push_back(l);
    pos = e + 1;
  }
  return out;
}

std::vector<std::string> split(const std::string& l) {
  std::vector<std::string> f;
  std::stringstream ss(l);
  std::string x;
  while (std::getline(ss, x, ',')) f.push_back(x);
  return f;
}

SequenceConfig small(std::uint64_t seed, int threads) {
  SequenceConfig c;
  c.seconds = 0.15;  // 3 frames (tests also run under ASan and qemu)
  c.seed = seed;
  c.threads = threads;
  return c;
}

TEST(RenderSequence, WritesTheEurocLayoutAndFormats) {
  const plv::test::TempDir tmp;
  const fs::path dir = temp_dir(tmp, "layout");
  SequenceStats st;
  std::string err;
  ASSERT_TRUE(write_sequence(dir.string(), small(4, 2), &st, &err)) << err;
  EXPECT_EQ(st.frames, 3);
  EXPECT_EQ(st.imu_samples, 31);
  const fs::path m = dir / "mav0";
  for (const char* f : {"body.yaml", "cam0/sensor.yaml", "imu0/sensor.yaml", "state_groundtruth_estimate0/sensor.yaml"})
    EXPECT_TRUE(fs::is_regular_file(m / f)) << f;

  // cam0/data.csv: EuRoC's header, CRLF, "<t>,<t>.png", monotonic at 50 ms, every file present.
  const std::vector<std::string> cam = lines(slurp(m / "cam0" / "data.csv"), true);
  ASSERT_EQ(cam.size(), 4U);
  EXPECT_EQ(cam[0], "#timestamp [ns],filename");
  long long prev = -1;
  for (std::size_t k = 1; k < cam.size(); ++k) {
    const std::vector<std::string> f = split(cam[k]);
    ASSERT_EQ(f.size(), 2U) << cam[k];
    const long long t = std::stoll(f[0]);
    EXPECT_EQ(f[1], f[0] + ".png");
    if (prev >= 0) {
      EXPECT_EQ(t - prev, 50'000'000);
    }
    prev = t;
    const std::string png = slurp(m / "cam0" / "data" / f[1]);
    ASSERT_GT(png.size(), 752U * 480U) << f[1];
    EXPECT_EQ(std::memcmp(png.data(), "\x89PNG\r\n\x1a\n", 8), 0);
  }
  std::size_t n_png = 0;
  for (const auto& e : fs::directory_iterator(m / "cam0" / "data")) n_png += e.path().extension() == ".png" ? 1 : 0;
  EXPECT_EQ(n_png, 3U);

  // imu0/data.csv: EuRoC's header, 7 columns, 5 ms steps covering the frames.
  const std::vector<std::string> imu = lines(slurp(m / "imu0" / "data.csv"), false);
  ASSERT_EQ(imu.size(), 32U);
  EXPECT_EQ(imu[0],
            "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],"
            "a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]");
  prev = -1;
  for (std::size_t k = 1; k < imu.size(); ++k) {
    const std::vector<std::string> f = split(imu[k]);
    ASSERT_EQ(f.size(), 7U) << imu[k];
    const long long t = std::stoll(f[0]);
    if (prev >= 0) {
      EXPECT_EQ(t - prev, 5'000'000);
    }
    prev = t;
    for (std::size_t i = 1; i < 7; ++i) EXPECT_TRUE(std::isfinite(std::stod(f[i])));
  }
  EXPECT_EQ(split(imu[1])[0], split(cam[1])[0]);  // the first frame is at the first IMU sample

  // Ground truth: EuRoC's header, 17 columns, unit quaternions, same stamps as the IMU, at rest.
  const std::vector<std::string> gt = lines(slurp(m / "state_groundtruth_estimate0" / "data.csv"), false);
  ASSERT_EQ(gt.size(), imu.size());
  EXPECT_EQ(gt[0].rfind("#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
                        "q_RS_z [], v_RS_R_x [m s^-1]",
                        0),
            0U);
  for (std::size_t k = 1; k < gt.size(); ++k) {
    const std::vector<std::string> f = split(gt[k]);
    ASSERT_EQ(f.size(), 17U) << gt[k];
    EXPECT_EQ(f[0], split(imu[k])[0]);
    const double qn = std::sqrt(std::stod(f[4]) * std::stod(f[4]) + std::stod(f[5]) * std::stod(f[5]) +
                                std::stod(f[6]) * std::stod(f[6]) + std::stod(f[7]) * std::stod(f[7]));
    EXPECT_NEAR(qn, 1.0, 1e-12);
    EXPECT_EQ(std::stod(f[8]), 0.0);               // v = 0 during the first second
    EXPECT_EQ(f[8].find('-'), std::string::npos);  // no "-0"
  }
  const std::string yaml = slurp(m / "imu0" / "sensor.yaml");
  EXPECT_NE(yaml.find("gyroscope_noise_density: 0.00016968"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("accelerometer_random_walk: 0.003"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("rate_hz: 200"), std::string::npos);
  const std::string cy = slurp(m / "cam0" / "sensor.yaml");
  EXPECT_NE(cy.find("intrinsics: [458.654, 457.296, 367.215, 248.375]"), std::string::npos) << cy;
  EXPECT_NE(cy.find("distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]"),
            std::string::npos);
  fs::remove_all(dir);
}

std::vector<std::pair<std::string, std::string>> all_files(const fs::path& root) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) out.emplace_back(fs::relative(e.path(), root).string(), slurp(e.path()));
  std::sort(out.begin(), out.end());
  return out;
}

TEST(RenderSequence, SameSeedSameBytesWhateverTheThreads) {
  const plv::test::TempDir tmp;
  const fs::path a = temp_dir(tmp, "det_a"), b = temp_dir(tmp, "det_b"), c = temp_dir(tmp, "det_c");
  std::string err;
  ASSERT_TRUE(write_sequence(a.string(), small(11, 1), nullptr, &err)) << err;
  ASSERT_TRUE(write_sequence(b.string(), small(11, 3), nullptr, &err)) << err;
  ASSERT_TRUE(write_sequence(c.string(), small(12, 2), nullptr, &err)) << err;
  const auto fa = all_files(a), fb = all_files(b), fc = all_files(c);
  ASSERT_EQ(fa.size(), fb.size());
  for (std::size_t i = 0; i < fa.size(); ++i) {
    EXPECT_EQ(fa[i].first, fb[i].first);
    EXPECT_TRUE(fa[i].second == fb[i].second) << fa[i].first << " differs between runs";
  }
  // Another seed: other IMU noise and other images.
  ASSERT_EQ(fa.size(), fc.size());
  int differing = 0;
  for (std::size_t i = 0; i < fa.size(); ++i) differing += fa[i].second != fc[i].second ? 1 : 0;
  EXPECT_GE(differing, 6);  // 3 PNGs, imu0 and ground-truth data.csv, plv_render.yaml
  for (const auto& d : {a, b, c}) fs::remove_all(d);
}

TEST(RenderSequence, RefusesToOverwriteUnlessAsked) {
  const plv::test::TempDir tmp;
  const fs::path dir = temp_dir(tmp, "overwrite");
  std::string err;
  ASSERT_TRUE(write_sequence(dir.string(), small(1, 1), nullptr, &err)) << err;
  EXPECT_FALSE(write_sequence(dir.string(), small(1, 1), nullptr, &err));
  EXPECT_NE(err.find("already exists"), std::string::npos) << err;
  SequenceConfig c = small(1, 1);
  c.overwrite = true;
  c.seconds = 0.1;  // 2 frames
  ASSERT_TRUE(write_sequence(dir.string(), c, nullptr, &err)) << err;
  std::size_t n_png = 0;
  for (const auto& e : fs::directory_iterator(dir / "mav0" / "cam0" / "data")) n_png += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(n_png, 2U);  // no stale frames from the first run
  fs::remove_all(dir);
}

TEST(RenderSequence, BadConfigurationsAreNamedErrors) {
  std::string err;
  SequenceData d;
  SequenceConfig c;
  c.seconds = -1;
  EXPECT_FALSE(make_sequence_data(c, &d, &err));
  EXPECT_NE(err.find("seconds"), std::string::npos) << err;
  c = SequenceConfig{};
  c.imu_rate_hz = 130;
  EXPECT_FALSE(make_sequence_data(c, &d, &err));
  EXPECT_NE(err.find("multiple"), std::string::npos) << err;
  c = SequenceConfig{};
  c.seconds = 0.1;
  EXPECT_FALSE(write_sequence("/proc/plv_render_cannot_write_here", c, nullptr, &err));
  EXPECT_NE(err.find("/proc/plv_render_cannot_write_here"), std::string::npos) << err;
}

}  // namespace
}  // namespace plv::render
