#pragma once
// What a dataset reader did with the rows it could not use: every dropped row is counted, and the first
// few reasons are kept as "<file>:<line>: <reason>" so that a replay can print them.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace plv::drivers::euroc {

struct ReadLog {
  static constexpr std::size_t kMaxMessages = 32;  ///< reasons kept; every drop is counted regardless

  std::uint64_t dropped_rows = 0;    ///< malformed, non-finite or out-of-order rows left out
  std::uint64_t gaps = 0;            ///< holes in a stream's timing (missing frames, IMU gaps)
  std::uint64_t missing_frames = 0;  ///< camera frames the gaps in cam0/data.csv stand for
  std::vector<std::string> messages;

  void drop(const std::string& file, int line, const std::string& why) {
    ++dropped_rows;
    note(file + ":" + std::to_string(line) + ": " + why);
  }
  void gap(const std::string& file, int line, const std::string& why) {
    ++gaps;
    note(file + ":" + std::to_string(line) + ": " + why);
  }
  void note(std::string m) {
    if (messages.size() < kMaxMessages) messages.push_back(std::move(m));
  }
  void merge(const ReadLog& o) {
    dropped_rows += o.dropped_rows;
    gaps += o.gaps;
    missing_frames += o.missing_frames;
    for (const std::string& m : o.messages) note(m);
  }
};

}  // namespace plv::drivers::euroc
