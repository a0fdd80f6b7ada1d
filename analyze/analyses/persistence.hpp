// Contact persistence P(T) (Rognon et al. §4.2): the fraction of the contacts active at t that
// are also active at t + T, even if broken in between, averaged over time origins t.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "frame.hpp"
#include "statistics.hpp"

namespace gs::analyze {

/// Accumulates per-frame contact lists (pairs keyed by grain ids), then computes P at every
/// lag. Each distinct contact gets a bitset of the frames where it is active; the numerator at
/// lag T is Σ_c popcount(b_c & (b_c >> T)), so the cost is (contacts × lags × frames / 64).
class ContactPersistence {
 public:
  /// max_lag 0 means half the number of frames.
  explicit ContactPersistence(std::size_t max_lag = 0) : m_max_lag(max_lag) {}

  void add(const Frame& frame);
  /// Throws InputError if no frame had contacts or fewer than 2 frames are evenly spaced in time.
  void compute();

  std::size_t frames() const { return m_frame_strain.size() - m_dropped; }
  /// Trailing frames left out because they break the even spacing in time.
  std::size_t dropped_frames() const { return m_dropped; }
  /// D = γ̇ T of each lag (strain), and P(D); P(0) = 1.
  const std::vector<double>& strain_lags() const { return m_lags; }
  const std::vector<double>& time_lags() const { return m_time_lags; }
  const std::vector<double>& values() const { return m_values; }
  /// P(D) ≈ A exp(−D / D_p) from the first lag on, over the points with P > floor; A < 1
  /// measures the contacts lost within one frame interval (collisions).
  ExponentialFit fit(double floor = 0.05) const;

  /// The coarsest frame interval (strain) at which D_p stays within its error bar
  /// (docs/accuracy.md, "Persistence: frame interval": +2–3 % at 0.1, +13–18 % at 0.5).
  static constexpr double needed_interval = 0.1;
  /// After compute(): whether the frames lie further apart than needed_interval (by more than
  /// 5 %), so that D_p comes out biased upwards.
  bool too_coarse() const { return m_lags.size() > 1 && m_lags[1] > needed_interval * 1.05; }

  /// The curve and its fit, after compute().
  struct Summary {
    std::size_t frames = 0, dropped_frames = 0;
    double from_strain = NAN;    ///< of the first frame added
    double frame_interval = NAN; ///< D of the first lag
    bool too_coarse = false;
    std::vector<double> time_lags, strain_lags, values;
    ExponentialFit fit;
  };
  Summary summary(double floor = 0.05) const;

 private:
  /// Contact key → dense index; open addressing with linear probing, because a general hash
  /// map spent most of the time of a 1000-frame analysis in its node allocations.
  class KeyIndex {
   public:
    std::uint32_t find_or_insert(std::uint64_t key);
    std::size_t size() const { return m_size; }
    bool empty() const { return m_size == 0; }

   private:
    void grow();
    static constexpr std::uint64_t empty_key = ~std::uint64_t(0);  // never a pair (i < j)
    std::vector<std::uint64_t> m_keys;
    std::vector<std::uint32_t> m_values;
    std::size_t m_size = 0;
    int m_shift = 64;
  };

  std::size_t m_max_lag;
  std::size_t m_dropped = 0;
  KeyIndex m_index;
  std::vector<std::uint32_t> m_last_frame;  ///< per contact: the last frame it was added in
  std::vector<std::vector<std::uint32_t>> m_frame_contacts;
  std::vector<double> m_frame_strain, m_frame_time;
  std::vector<double> m_lags, m_time_lags, m_values;
};

/// How far two persistence curves lie apart: the largest |P_other(D) − P_reference(D)| over the
/// reference's lags D within the other's range, the other linearly interpolated in D. Curves of
/// runs that differ only in I collapse (Rognon et al. §4.2) when this is small (< 0.05).
double collapse_difference(const ContactPersistence& reference, const ContactPersistence& other);

}  // namespace gs::analyze
