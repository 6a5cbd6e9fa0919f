// Issue 13 items 1-3: the load-time checks of plv_replay / plv_latency (plv/app/load_sequence.hpp,
// sequence_checks.hpp, calibration_loader.hpp). Each case is built on the fly from a shared EuRoC clip in
// a per-test temporary folder: cam0/data and the ground truth are symlinked, only the small CSV / YAML
// files are copied and modified. The load step must give the case's code and severity with a message
// naming the file or time; the program (plv_replay as a process) must refuse with a non-zero exit status
// before the run. The clean clips give no finding.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "common/temp_dir.hpp"
#include "plv/app/accuracy_coverage.hpp"
#include "plv/app/load_sequence.hpp"
#include "plv/app/sequence_checks.hpp"
#include "plv/health/report.hpp"

namespace {

namespace fs = std::filesystem;
using plv::health::Code;
using plv::health::Severity;
using Edit = std::function<std::string(const std::string&)>;

const std::string kEuroc = PLV_EUROC_DIR;

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

/// Applies fn to each data row (not '#', not empty) split at commas; fn returns false to drop the row.
std::string map_rows(const std::string& text, const std::function<bool(std::vector<std::string>&)>& fn) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') {
      out += line + "\n";
      continue;
    }
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string item;
    while (std::getline(ls, item, ',')) f.push_back(item);
    if (!fn(f)) continue;
    std::string joined;
    for (std::size_t i = 0; i < f.size(); ++i) joined += (i ? "," : "") + f[i];
    out += joined + "\n";
  }
  return out;
}

std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in the file";
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

struct Edits {
  Edit cam_csv, imu_csv, cam_yaml, imu_yaml;
};

/// <tmp>/mav0 from the clip: cam0/data and the ground truth symlinked, the four small files edited.
std::string make_clip(const plv::test::TempDir& tmp, const std::string& clip, const Edits& e) {
  const std::string src = kEuroc + "/" + clip + "/mav0", dst = tmp.file("mav0");
  fs::create_directories(dst + "/cam0");
  fs::create_directories(dst + "/imu0");
  fs::create_symlink(src + "/cam0/data", dst + "/cam0/data");
  fs::create_symlink(src + "/state_groundtruth_estimate0", dst + "/state_groundtruth_estimate0");
  auto put = [&](const std::string& rel, const Edit& edit) {
    const std::string text = read_text(src + "/" + rel);
    write_text(dst + "/" + rel, edit ? edit(text) : text);
  };
  put("cam0/data.csv", e.cam_csv);
  put("cam0/sensor.yaml", e.cam_yaml);
  put("imu0/data.csv", e.imu_csv);
  put("imu0/sensor.yaml", e.imu_yaml);
  return dst;
}

bool have_clips() { return fs::exists(kEuroc + "/MH_05_difficult_clip/mav0/cam0/data.csv"); }

/// check_sequence over a loaded folder.
struct Loaded {
  bool loaded = false, ok = false;
  std::unique_ptr<plv::health::Registry> reg = std::make_unique<plv::health::Registry>();
  plv::drivers::euroc::EurocSequence seq;
};

Loaded load(const std::string& dir) {
  Loaded l;
  std::string err;
  l.loaded = l.seq.load(dir, &err);
  EXPECT_TRUE(l.loaded) << err;
  if (l.loaded) l.ok = plv::replay::check_sequence(l.seq, *l.reg);
  return l;
}

/// The finding with `code`, asserting its severity and that its message contains `text`.
void expect_finding(const Loaded& l, Code code, Severity sev, const std::string& text) {
  const plv::health::Finding* f = l.reg->find(code);
  ASSERT_NE(f, nullptr) << "no " << plv::health::to_string(code) << "; findings:\n"
                        << plv::health::format_console(*l.reg);
  EXPECT_EQ(f->severity, sev) << f->message;
  EXPECT_NE(std::string(f->message).find(text), std::string::npos) << f->message;
  EXPECT_EQ(l.ok, !l.reg->has_refusal());
}

std::int64_t first_stamp(const std::string& clip, const std::string& rel) {
  std::int64_t t = 0;
  map_rows(read_text(kEuroc + "/" + clip + "/mav0/" + rel), [&](std::vector<std::string>& f) {
    if (t == 0) t = std::stoll(f[0]);
    return true;
  });
  return t;
}
std::int64_t last_stamp(const std::string& clip, const std::string& rel) {
  std::int64_t t = 0;
  map_rows(read_text(kEuroc + "/" + clip + "/mav0/" + rel), [&](std::vector<std::string>& f) {
    t = std::stoll(f[0]);
    return true;
  });
  return t;
}

#define REQUIRE_CLIPS() \
  if (!have_clips()) GTEST_SKIP() << "EuRoC clips not found at " << kEuroc << " (../shared absent)"

const char* kMh05 = "MH_05_difficult_clip";

TEST(LoadChecks, CleanClipsGiveNoFinding) {
  REQUIRE_CLIPS();
  for (const char* clip : {"MH_05_difficult_clip", "V1_01_easy_clip"}) {
    const Loaded l = load(kEuroc + "/" + clip);
    EXPECT_TRUE(l.ok) << clip;
    EXPECT_EQ(l.reg->size(), 0) << clip << ":\n" << plv::health::format_console(*l.reg);
  }
}

TEST(LoadChecks, ImuEndingFiveSecondsEarlyIsAWarning) {
  REQUIRE_CLIPS();
  const plv::test::TempDir tmp;
  const std::int64_t cut = last_stamp(kMh05, "cam0/data.csv") - 5'000'000'000;
  Edits e;
  e.imu_csv = [&](const std::string& t) {
    return map_rows(t, [&](std::vector<std::string>& f) { return std::stoll(f[0]) <= cut; });
  };
  const Loaded l = load(make_clip(tmp, kMh05, e));
  expect_finding(l, Code::kImuEndsBeforeCamera, Severity::kWarning, "frames");
  EXPECT_TRUE(l.ok);
}

TEST(LoadChecks, ImuStartingTwoSecondsLateIsAWarning) {
  REQUIRE_CLIPS();
  const plv::test::TempDir tmp;
  const std::int64_t start = first_stamp(kMh05, "cam0/data.csv") + 2'000'000'000;
  Edits e;
  e.imu_csv = [&](const std::string& t) {
    return map_rows(t, [&](std::vector<std::string>& f) { return std::stoll(f[0]) >= start; });
  };
  const Loaded l = load(make_clip(tmp, kMh05, e));
  expect_finding(l, Code::kImuStartsAfterCamera, Severity::kWarning, "frames");
}

Edit shift_imu_clock() {
  return [](const std::string& t) {
    return map_rows(t, [](std::vector<std::string>& f) {
      f[0] = std::to_string(std::stoll(f[0]) + 1'000'000'000'000'000);  // +1e6 s: another clock
      return true;
    });
  };
}

TEST(LoadChecks, ImuOnAnotherClockIsRefused) {
  REQUIRE_CLIPS();
  const plv::test::TempDir tmp;
  Edits e;
  e.imu_csv = shift_imu_clock();
  const Loaded l = load(make_clip(tmp, kMh05, e));
  expect_finding(l, Code::kClockDomain, Severity::kRefusal, "");
  EXPECT_FALSE(l.ok);
}

TEST(LoadChecks, CameraStampsInMicrosecondsAreRefused) {
  REQUIRE_CLIPS();
  const plv::test::TempDir tmp;
  Edits e;
  e.cam_csv = [](const std::string& t) {
    return map_rows(t, [](std::vector<std::string>& f) {
      f[0] = std::to_string(std::stoll(f[0]) / 1000);
      return true;
    });
  };
  const Loaded l = load(make_clip(tmp, kMh05, e));
  expect_finding(l, Code::kCameraTimestampUnits, Severity::kRefusal, "");
}

Edit scale_imu(int first_col, double s) {
  return [=](const std::string& t) {
    return map_rows(t, [=](std::vector<std::string>& f) {
      for (int i = first_col; i < first_col + 3; ++i) {
        char b[64];
        std::snprintf(b, sizeof b, "%.17g", std::stod(f[static_cast<std::size_t>(i)]) * s);
        f[static_cast<std::size_t>(i)] = b;
      }
      return true;
    });
  };
}

TEST(LoadChecks, GyroInDegreesPerSecondIsRefused) {
  REQUIRE_CLIPS();
  const plv::test::TempDir tmp;
  Edits e;
  e.imu_csv = scale_imu(1, 57.29577951308232);
  const Loaded l = load(make_clip(tmp, kMh05, e));
  expect_finding(l, Code::kGyroUnits, Severity::kRefusal, "");
}

TEST(LoadChecks, AccelerometerInGIsRefused) {
  REQUIRE_CLIPS();
  const plv::test::TempDir tmp;
  Edits e;
  e.imu_csv = scale_imu(4, 1.0 / 9.80665);
  const Loaded l = load(make_clip(tmp, kMh05, e));
  expect_finding(l, Code::kAccelUnits, Severity::kRefusal, "");
}

TEST(LoadChecks, ImuAt100HzDeclared200IsAWarning) {
  REQUIRE_CLIPS();
  const plv::test::TempDir tmp;
  Edits e;
  int k = 0;
  e.imu_csv = [&](const std::string& t) {
    return map_rows(t, [&](std::vector<std::string>&) { return k++ % 2 == 0; });
  };
  const Loaded l = load(make_clip(tmp, kMh05, e));
  expect_finding(l, Code::kImuRateMismatch, Severity::kWarning, "");
}

TEST(LoadChecks, TinyFocalLengthIsRefused) {
  REQUIRE_CLIPS();
  const plv::test::TempDir tmp;
  Edits e;
  e.cam_yaml = [](const std::string& t) { return replace_once(t, "458.654, 457.296", "1e-300, 1e-300"); };
  const Loaded l = load(make_clip(tmp, kMh05, e));
  expect_finding(l, Code::kCalibFocal, Severity::kRefusal, "");
  EXPECT_NE(std::string(l.reg->find(Code::kCalibFocal)->source).find("cam0/sensor.yaml"), std::string::npos);
}

TEST(LoadChecks, PrincipalPointOutsideTheImageIsRefused) {
  REQUIRE_CLIPS();
  const plv::test::TempDir tmp;
  Edits e;
  e.cam_yaml = [](const std::string& t) { return replace_once(t, "367.215, 248.375", "900.0, 248.375"); };
  expect_finding(load(make_clip(tmp, kMh05, e)), Code::kCalibPrincipalPoint, Severity::kRefusal, "");
}

TEST(LoadChecks, LeverArmInMillimetresIsRefused) {
  REQUIRE_CLIPS();
  const plv::test::TempDir tmp;
  Edits e;
  e.cam_yaml = [](const std::string& t) {
    std::string s = replace_once(t, "-0.0216401454975", "-21.6401454975");
    return replace_once(s, "-0.064676986768", "-64.676986768");
  };
  expect_finding(load(make_clip(tmp, kMh05, e)), Code::kCalibLeverArm, Severity::kRefusal, "");
}

Edit move_imu_body() {
  return [](const std::string& t) { return replace_once(t, "[1.0, 0.0, 0.0, 0.0,", "[1.0, 0.0, 0.0, 0.05,"); };
}

TEST(LoadChecks, ImuBodyTransformIsRefusedNotIgnored) {
  REQUIRE_CLIPS();
  const plv::test::TempDir tmp;
  Edits e;
  e.imu_yaml = move_imu_body();
  expect_finding(load(make_clip(tmp, kMh05, e)), Code::kCalibImuBodyTransform, Severity::kRefusal,
                 "T_BS is not identity");
}

TEST(LoadChecks, ImageSizeDifferentFromTheCalibrationIsRefused) {
  REQUIRE_CLIPS();
  const plv::test::TempDir tmp;
  Edits e;
  e.cam_yaml = [](const std::string& t) { return replace_once(t, "[752, 480]", "[752, 470]"); };
  const Loaded l = load(make_clip(tmp, kMh05, e));
  expect_finding(l, Code::kImageSizeMismatch, Severity::kRefusal, "");
  EXPECT_NE(std::string(l.reg->find(Code::kImageSizeMismatch)->source).find(".png"), std::string::npos);
}

TEST(LoadChecks, EveryRejectedRowIsCountedAndTheConsoleSaysHowManyMore) {
  REQUIRE_CLIPS();
  const plv::test::TempDir tmp;
  Edits e;
  int k = 0;
  e.imu_csv = [&](const std::string& t) {
    return map_rows(t, [&](std::vector<std::string>& f) {
      if (++k % 50 == 0) f[3] = "nan";  // 85 rows of 4291
      return true;
    });
  };
  const Loaded l = load(make_clip(tmp, kMh05, e));
  const std::uint64_t bad = static_cast<std::uint64_t>(k / 50);
  EXPECT_EQ(l.seq.log.dropped_rows, bad);
  EXPECT_EQ(l.seq.log.dropped_in(l.seq.mav0_dir + "/imu0/data.csv"), bad);
  EXPECT_EQ(l.seq.log.messages.size() + l.seq.log.left_out, bad);
  EXPECT_EQ(l.reg->count(Code::kRowsDropped), 1u);  // one finding per file and reason ...
  const plv::health::Finding* f = l.reg->find(Code::kRowsDropped);
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->severity, Severity::kWarning);
  EXPECT_NE(std::string(f->message).find(std::to_string(bad) + " row(s) dropped"), std::string::npos) << f->message;
  EXPECT_NE(std::string(f->message).find("imu0/data.csv:51"), std::string::npos) << f->message;
  EXPECT_TRUE(l.ok);
}

TEST(AccuracyCoverage, FewPosesOrASmallPartOfTheRunIsNotMeaningful) {
  EXPECT_FALSE(plv::replay::accuracy_meaningful(5, 400));
  EXPECT_FALSE(plv::replay::accuracy_meaningful(49, 60));
  EXPECT_FALSE(plv::replay::accuracy_meaningful(150, 400));
  EXPECT_TRUE(plv::replay::accuracy_meaningful(50, 100));
  EXPECT_TRUE(plv::replay::accuracy_meaningful(390, 400));
}

TEST(PngSize, GarbageAndTruncatedHeadersAreErrorsNotCrashes) {
  const plv::test::TempDir tmp;
  std::string err;
  int w = 0, h = 0;
  EXPECT_FALSE(plv::replay::png_size(tmp.file("missing.png"), &w, &h, &err));
  const std::string sig = std::string("\x89PNG\r\n\x1a\n", 8);
  const std::string ihdr = sig + std::string("\0\0\0\x0dIHDR\0\0\x02\xf0\0\0\x01\xe0", 16);
  write_text(tmp.file("ok.png"), ihdr);
  ASSERT_TRUE(plv::replay::png_size(tmp.file("ok.png"), &w, &h, &err)) << err;
  EXPECT_EQ(w, 752);
  EXPECT_EQ(h, 480);
  std::srand(7);
  for (int i = 0; i < 200; ++i) {
    std::string g = i % 2 ? ihdr.substr(0, static_cast<std::size_t>(std::rand() % 24)) : ihdr;
    if (i % 2 == 0) g[static_cast<std::size_t>(std::rand() % 24)] = static_cast<char>(std::rand());
    write_text(tmp.file("g.png"), g);
    if (plv::replay::png_size(tmp.file("g.png"), &w, &h, &err)) {
      EXPECT_GT(w, 0);
      EXPECT_GT(h, 0);
    } else {
      EXPECT_NE(err.find("g.png"), std::string::npos) << err;
    }
  }
}

// ---- The program: plv_replay refuses before the run, with the message on stderr and exit status 1.

struct ProgramRun {
  int status = -1;
  std::string err, out;
};

ProgramRun run_replay(const plv::test::TempDir& tmp, const std::string& dataset, const std::string& extra) {
  ProgramRun r;
  const std::string out = tmp.file("out"), so = tmp.file("stdout.txt"), se = tmp.file("stderr.txt");
  const std::string cmd = std::string("timeout 120 '") + PLV_REPLAY_BIN + "' --dataset '" + dataset + "' --out '" +
                          out + "' " + extra + " > '" + so + "' 2> '" + se + "'";
  const int st = std::system(cmd.c_str());
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.err = read_text(se);
  r.out = read_text(so);
  return r;
}

TEST(PlvReplayRefuses, ImuOnAnotherClockWithRealtimeExitsAtOnce) {
  REQUIRE_CLIPS();
  const plv::test::TempDir tmp;
  Edits e;
  e.imu_csv = shift_imu_clock();
  const ProgramRun r = run_replay(tmp, make_clip(tmp, kMh05, e), "--realtime");
  EXPECT_EQ(r.status, 1) << r.err;  // 124 would be the timeout: the old hang
  EXPECT_NE(r.err.find("refusal [clock_domain]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the run does not start"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp.file("out/trajectory.tum")));
}

TEST(PlvReplayRefuses, ImuBodyTransformAsPlvLiveDoes) {
  REQUIRE_CLIPS();
  const plv::test::TempDir tmp;
  Edits e;
  e.imu_yaml = move_imu_body();
  const ProgramRun r = run_replay(tmp, make_clip(tmp, kMh05, e), "");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("refusal [calib_imu_body_transform]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("T_BS is not identity"), std::string::npos) << r.err;
}

TEST(PlvReplayRefuses, GyroInDegreesPerSecond) {
  REQUIRE_CLIPS();
  const plv::test::TempDir tmp;
  Edits e;
  e.imu_csv = scale_imu(1, 57.29577951308232);
  const ProgramRun r = run_replay(tmp, make_clip(tmp, kMh05, e), "");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("refusal [gyro_units]"), std::string::npos) << r.err;
}

TEST(PlvReplayWarns, ImuEndingEarlyRunsWithTheWarningOnStderr) {
  REQUIRE_CLIPS();
  const plv::test::TempDir tmp;
  const std::int64_t cut = last_stamp("V1_01_easy_clip", "cam0/data.csv") - 1'000'000'000;
  Edits e;
  e.imu_csv = [&](const std::string& t) {
    return map_rows(t, [&](std::vector<std::string>& f) { return std::stoll(f[0]) <= cut; });
  };
  const ProgramRun r = run_replay(tmp, make_clip(tmp, "V1_01_easy_clip", e), "--max-frames 30");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("warning [imu_ends_before_camera]"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("refusal"), std::string::npos) << r.err;
  // 30 frames: the accuracy figures say how many poses they cover and that it is too few.
  EXPECT_NE(r.out.find("accuracy below over"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("do not describe the run"), std::string::npos) << r.out;
}

TEST(PlvReplayClean, NoFindingOnTheCleanClip) {
  REQUIRE_CLIPS();
  const plv::test::TempDir tmp;
  const ProgramRun r = run_replay(tmp, kEuroc + "/V1_01_easy_clip", "--max-frames 30");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("load-time checks"), std::string::npos) << r.err;
}

}  // namespace
