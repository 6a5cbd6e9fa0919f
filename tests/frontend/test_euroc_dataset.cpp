// The ASL CSV readers of plv_frontend (image list, ground truth, gyro): valid files with CRLF and
// comments parse; every malformed row is an error naming the file and the line; nothing crashes on
// random corruption.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "plv/frontend/euroc_dataset.hpp"

namespace plv::frontend {
namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

const char* kGt =
    "#timestamp,p_x,p_y,p_z,q_w,q_x,q_y,q_z,v_x,v_y,v_z,b_w_x,b_w_y,b_w_z,b_a_x,b_a_y,b_a_z\r\n"
    "1000,1,2,3,1,0,0,0,0,0,0,0.1,0.2,0.3,0,0,0\r\n"
    "2000,1.5,2,3,1,0,0,0,0,0,0,0.1,0.2,0.3,0,0,0\r\n";
const char* kImu = "#timestamp,w_x,w_y,w_z,a_x,a_y,a_z\n1000,0.1,0.2,0.3,0,0,9.8\n1005,0.1,0.2,0.3,0,0,9.8\n";

TEST(EurocCsv, ValidFilesParse) {
  std::vector<GroundTruthPose> gt;
  std::string err;
  ASSERT_TRUE(read_groundtruth(write_file("plv_gt.csv", kGt), &gt, &err)) << err;
  ASSERT_EQ(gt.size(), 2u);
  EXPECT_EQ(gt[1].t_ns, 2000);
  EXPECT_DOUBLE_EQ(gt[1].p_I_in_G.x(), 1.5);
  EXPECT_DOUBLE_EQ(gt[0].b_g.z(), 0.3);
  std::vector<GyroSample> imu;
  ASSERT_TRUE(read_gyro(write_file("plv_imu.csv", kImu), &imu, &err)) << err;
  ASSERT_EQ(imu.size(), 2u);
  EXPECT_DOUBLE_EQ(imu[0].w.y(), 0.2);
  const std::string cam0 = ::testing::TempDir() + "plv_cam0";
  std::filesystem::create_directories(cam0);
  write_file("plv_cam0/data.csv", "#timestamp [ns],filename\r\n1000,1000.png\r\n2000,2000.png\r\n");
  std::vector<ImageEntry> images;
  ASSERT_TRUE(read_image_list(cam0, &images, &err)) << err;
  ASSERT_EQ(images.size(), 2u);
  EXPECT_EQ(images[1].path, cam0 + "/data/2000.png");
}

TEST(EurocCsv, MalformedRowsNameFileAndLine) {
  std::string err;
  std::vector<GroundTruthPose> gt;
  const std::string bad_gt = write_file("plv_bad_gt.csv", "#header\n1000,1,2,3,1,0,0,0\n2000,1,x,3,1,0,0,0\n");
  EXPECT_FALSE(read_groundtruth(bad_gt, &gt, &err));
  EXPECT_EQ(err, bad_gt + ":3: malformed ground-truth line");
  const std::string nan_gt = write_file("plv_nan_gt.csv", "1000,1,2,nan,1,0,0,0\n");
  EXPECT_FALSE(read_groundtruth(nan_gt, &gt, &err));
  EXPECT_EQ(err, nan_gt + ":1: malformed ground-truth line");
  std::vector<GyroSample> imu;
  const std::string short_imu = write_file("plv_short_imu.csv", "1000,0.1,0.2\n");
  EXPECT_FALSE(read_gyro(short_imu, &imu, &err));
  EXPECT_EQ(err, short_imu + ":1: malformed IMU line");
  EXPECT_FALSE(read_gyro("/nonexistent/imu.csv", &imu, &err));
  EXPECT_EQ(err, "/nonexistent/imu.csv: cannot open");
  const std::string cam0 = ::testing::TempDir() + "plv_cam0_bad";
  std::filesystem::create_directories(cam0);
  write_file("plv_cam0_bad/data.csv", "1000,1000.png\n2000\n");
  std::vector<ImageEntry> images;
  EXPECT_FALSE(read_image_list(cam0, &images, &err));
  EXPECT_EQ(err, cam0 + "/data.csv:2: expected 'timestamp,filename'");
}

TEST(EurocCsv, CorruptedFilesNeverCrash) {
  std::mt19937_64 rng(7);
  const std::string good = kGt;
  int rejected = 0;
  for (int k = 0; k < 500; ++k) {
    std::string s = good;
    for (int e = 0; e < 3; ++e) {
      const std::size_t pos = rng() % (s.size() + 1);
      if (rng() % 2 == 0 && pos < s.size()) {
        s[pos] = static_cast<char>(rng() % 256);
      } else {
        s.resize(pos);
      }
    }
    std::vector<GroundTruthPose> gt;
    std::string err;
    const std::string path = write_file("plv_fuzz_gt.csv", s);
    if (!read_groundtruth(path, &gt, &err)) {
      ++rejected;
      ASSERT_EQ(err.rfind(path + ":", 0), 0u) << err;
    } else {
      for (const GroundTruthPose& g : gt) ASSERT_TRUE(g.p_I_in_G.allFinite());
    }
  }
  EXPECT_GT(rejected, 50);
}

}  // namespace
}  // namespace plv::frontend
