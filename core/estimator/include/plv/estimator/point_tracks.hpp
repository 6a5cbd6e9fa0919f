#pragma once
// Fixed-capacity store of tracks (points, lines) over the clone window, keyed by the front end's track id.
// One observation per clone slot; a bit mask says which slots a track has.
#include <array>
#include <cstdint>

#include "plv/estimator/types.hpp"

namespace plv {

/// Undistorted normalised image coordinates of a tracked point in the current frame.
struct PointObservation {
  std::uint64_t track_id = 0;
  Vec2 uv = Vec2::Zero();
};

/// A normalised image coordinate that a camera can produce: finite and within 20 (about 87
/// degrees off the optical axis).
inline bool is_plausible_image_point(const Vec2& uv) { return uv.allFinite() && uv.cwiseAbs().maxCoeff() <= 20.0; }

inline bool is_valid(const PointObservation& o) { return is_plausible_image_point(o.uv); }
inline Vec2 to_measurement(const PointObservation& o) { return o.uv; }

/// A track over the clone window: one measurement per clone slot.
template <typename Meas, int N>
struct Track {
  static_assert(N <= 64, "slot masks are 64-bit");
  std::uint64_t id = 0;
  std::uint64_t slot_mask = 0;  ///< which clone slots hold an observation
  std::array<Meas, N> obs;      ///< measurement per slot
  Meas pending{};               ///< measurement in the frame being processed (no clone yet)
  bool has_pending = false;
  int count() const { return __builtin_popcountll(slot_mask); }
};

template <int N>
using PointTrack = Track<Vec2, N>;

/// Open-addressing id -> index map plus the track array; nothing allocates after construction.
template <typename TrackT, int MaxTracks>
class TrackStore {
 public:
  static constexpr int kCapacity = MaxTracks;
  static constexpr int kTableSize = 2 * MaxTracks;  // load factor <= 0.5

  TrackStore() { clear(); }

  void clear() {
    table_.fill(kEmpty);
    for (int i = 0; i < MaxTracks; ++i) free_[i] = MaxTracks - 1 - i;
    num_free_ = MaxTracks;
    num_active_ = 0;
    for (auto& a : active_) a = false;
  }

  /// Index of the track with this id, or -1.
  int find(std::uint64_t id) const {
    std::size_t h = hash(id);
    for (int probe = 0; probe < kTableSize; ++probe, h = (h + 1) % kTableSize) {
      const int t = table_[h];
      if (t == kEmpty) return -1;
      if (tracks_[t].id == id) return t;
    }
    return -1;
  }

  /// Index of the existing or a new track with this id; -1 when the store is full.
  int find_or_insert(std::uint64_t id) {
    std::size_t h = hash(id);
    for (int probe = 0; probe < kTableSize; ++probe, h = (h + 1) % kTableSize) {
      const int t = table_[h];
      if (t == kEmpty) break;
      if (tracks_[t].id == id) return t;
    }
    if (num_free_ == 0) return -1;
    const int t = free_[--num_free_];
    table_[h] = t;
    TrackT& tr = tracks_[t];
    tr.id = id;
    tr.slot_mask = 0;
    tr.has_pending = false;
    active_[t] = true;
    ++num_active_;
    return t;
  }

  /// Remove track t (linear probing with backward-shift deletion keeps lookups exact).
  void erase(int t) {
    std::size_t h = hash(tracks_[t].id);
    while (table_[h] != t) h = (h + 1) % kTableSize;
    std::size_t hole = h;
    std::size_t j = h;
    for (;;) {
      j = (j + 1) % kTableSize;
      const int u = table_[j];
      if (u == kEmpty) break;
      const std::size_t home = hash(tracks_[u].id);
      // Move u into the hole if its home position is not cyclically in (hole, j].
      const bool in_range = hole <= j ? (home > hole && home <= j) : (home > hole || home <= j);
      if (!in_range) {
        table_[hole] = u;
        hole = j;
      }
    }
    table_[hole] = kEmpty;
    active_[t] = false;
    free_[num_free_++] = t;
    --num_active_;
  }

  bool active(int t) const { return active_[t]; }
  TrackT& operator[](int t) { return tracks_[t]; }
  const TrackT& operator[](int t) const { return tracks_[t]; }
  int num_active() const { return num_active_; }

 private:
  static constexpr int kEmpty = -1;
  static std::size_t hash(std::uint64_t id) {
    id ^= id >> 33;
    id *= 0xff51afd7ed558ccdULL;
    id ^= id >> 33;
    return static_cast<std::size_t>(id % kTableSize);
  }

  std::array<TrackT, MaxTracks> tracks_;
  std::array<int, kTableSize> table_;
  std::array<int, MaxTracks> free_;
  std::array<bool, MaxTracks> active_;
  int num_free_ = 0;
  int num_active_ = 0;
};

template <int N, int MaxTracks>
using PointTrackStore = TrackStore<PointTrack<N>, MaxTracks>;

}  // namespace plv
