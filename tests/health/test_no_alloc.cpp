// The parts the estimator and sensor threads call allocate nothing after construction: the registry's
// record(), the IMU / stamp / coverage / image monitors and the health monitor (plv::alloc_counter).
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "plv/health/coverage.hpp"
#include "plv/health/gyro_vision.hpp"
#include "plv/health/health_monitor.hpp"
#include "plv/health/image_monitor.hpp"
#include "plv/health/imu_monitor.hpp"
#include "plv/platform/alloc_counter.hpp"
#include "synthetic_streams.hpp"

namespace plv::health {
namespace {

namespace alloc_counter = platform::alloc_counter;

TEST(HealthNoAlloc, CounterSeesAllocations) { EXPECT_GE(alloc_counter::probe(), 2); }

TEST(HealthNoAlloc, MonitorsAndRegistryAllocateNothing) {
  test::SyntheticSpec spec;
  auto imu = test::synthetic_imu(spec);
  for (std::size_t i = 2000; i < 2800; ++i) imu[i].accel_m_s2 /= 9.81;  // 4 s in g: findings to record
  imu.erase(imu.begin() + 1000, imu.begin() + 1020);
  const auto frames = test::synthetic_frames(spec);
  std::vector<std::uint8_t> img(752 * 480, 90);
  for (std::size_t i = 0; i < img.size(); i += 7) img[i] = 200;

  auto reg = std::make_unique<Registry>();
  auto imu_mon = std::make_unique<ImuMonitor>(imu_check_config(100.0), reg.get(), "imu");  // rate mismatch too
  auto cov = std::make_unique<CoverageMonitor>(CoverageMonitor::Mode::kLive, CoverageConfig{}, reg.get(), "imu", "cam");
  ImageCheckConfig icfg;
  icfg.expected_width = 752;
  icfg.expected_height = 480;
  auto img_mon = std::make_unique<ImageMonitor>(icfg, reg.get(), "cam");
  auto gv = std::make_unique<GyroVisionMonitor>(GyroVisionConfig{}, reg.get(), "imu");
  auto health = std::make_unique<HealthMonitor>(HealthConfig{}, reg.get());
  Mat<15, 15> P = Mat<15, 15>::Identity() * 1e-4;

  alloc_counter::start();
  std::size_t f = 0;
  long frozen = 0;
  for (std::size_t i = 0; i < imu.size(); ++i) {
    imu_mon->feed(imu[i], static_cast<long>(i));
    cov->on_imu(imu[i].t_ns);
    while (f < frames.size() && frames[f] <= imu[i].t_ns) {
      cov->on_frame(frames[f]);
      frozen += img_mon->feed(ImageView{img.data(), 752, 480, 752, 1}, frames[f], static_cast<long>(f)).frozen;
      gv->feed(frames[f], 57.3 * 0.02, 0.02);
      FrameHealthInput in;
      in.t_ns = frames[f];
      in.vision_update = f < 200;  // then no update: degraded, lost
      in.tracks_tested = 40;
      in.tracks_rejected = 2;
      in.nis_accepted = 38 * 7 * 0.9;
      in.dof_accepted = 38 * 7;
      set_covariance(P, in);
      health->update(in);
      ++f;
    }
  }
  imu_mon->finish();
  cov->finish();
  const long n = alloc_counter::stop();
  EXPECT_EQ(n, 0) << "heap allocations in the monitors";
  // The run did exercise the recording paths.
  EXPECT_GT(reg->count(Code::kAccelUnits) + reg->count(Code::kAccelMagnitude), 0u);
  EXPECT_GT(reg->count(Code::kImuRateMismatch), 0u);
  EXPECT_GT(reg->count(Code::kImuGap), 0u);
  EXPECT_GT(reg->count(Code::kCameraFrozen), 0u);
  EXPECT_GT(reg->count(Code::kGyroUnits), 0u);
  EXPECT_GT(reg->count(Code::kHealthLost), 0u);
  EXPECT_GT(frozen, 100);
  EXPECT_EQ(health->summary().final_state, HealthState::kLost);
}

}  // namespace
}  // namespace plv::health
