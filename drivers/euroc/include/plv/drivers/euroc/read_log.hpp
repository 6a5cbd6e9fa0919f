#pragma once
// What a dataset reader did with the rows it could not use: every dropped row is counted, per file and
// reason, and the first few reasons are kept as "<file>:<line>: <reason>" so that a replay can print
// them; the reasons beyond those are counted (left_out), so a console can say how many more there were.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace plv::drivers::euroc {

struct ReadLog {
  static constexpr std::size_t kMaxMessages = 32;  ///< reasons kept; every drop is counted regardless

  /// Rows dropped (gap: false) or gaps found (gap: true) in one file for one reason.
  struct Tally {
    std::string file;
    std::string reason;
    bool gap = false;
    std::uint64_t count = 0;
    int first_line = 0;
  };

  std::uint64_t dropped_rows = 0;    ///< malformed, non-finite or out-of-order rows left out
  std::uint64_t gaps = 0;            ///< holes in a stream's timing (missing frames, IMU gaps)
  std::uint64_t missing_frames = 0;  ///< camera frames the gaps in cam0/data.csv stand for
  std::uint64_t left_out = 0;        ///< messages not kept (beyond kMaxMessages)
  std::vector<std::string> messages;
  std::vector<Tally> tallies;  ///< per (file, reason, gap): a few entries, in order of first occurrence

  void drop(const std::string& file, int line, const std::string& why) {
    ++dropped_rows;
    tally(file, why, false, line, 1);
    note(file + ":" + std::to_string(line) + ": " + why);
  }
  /// A gap; `kind` groups the tally ("IMU gap", "camera gap"), `why` is the message's text.
  void gap(const std::string& file, int line, const std::string& why, const std::string& kind = "gap") {
    ++gaps;
    tally(file, kind, true, line, 1);
    note(file + ":" + std::to_string(line) + ": " + why);
  }
  void note(std::string m) {
    if (messages.size() < kMaxMessages) {
      messages.push_back(std::move(m));
    } else {
      ++left_out;
    }
  }
  /// Rows dropped from `file` (all reasons).
  std::uint64_t dropped_in(const std::string& file) const {
    std::uint64_t n = 0;
    for (const Tally& t : tallies) n += (!t.gap && t.file == file) ? t.count : 0;
    return n;
  }
  void merge(const ReadLog& o) {
    dropped_rows += o.dropped_rows;
    gaps += o.gaps;
    missing_frames += o.missing_frames;
    left_out += o.left_out;
    for (const std::string& m : o.messages) note(m);
    for (const Tally& t : o.tallies) tally(t.file, t.reason, t.gap, t.first_line, t.count);
  }

 private:
  void tally(const std::string& file, const std::string& reason, bool is_gap, int line, std::uint64_t n) {
    for (Tally& t : tallies) {
      if (t.gap == is_gap && t.file == file && t.reason == reason) {
        t.count += n;
        return;
      }
    }
    tallies.push_back(Tally{file, reason, is_gap, n, line});
  }
};

}  // namespace plv::drivers::euroc
