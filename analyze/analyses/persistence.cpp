#include "persistence.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include "error.hpp"

namespace gs::analyze {

void ContactPersistence::KeyIndex::grow() {
  const std::size_t capacity = m_keys.empty() ? 1024 : 2 * m_keys.size();
  std::vector<std::uint64_t> keys(capacity, empty_key);
  std::vector<std::uint32_t> values(capacity, 0);
  m_shift = 64 - std::countr_zero(capacity);
  for (std::size_t k = 0; k < m_keys.size(); ++k) {
    if (m_keys[k] == empty_key) continue;
    std::size_t slot = (m_keys[k] * 0x9E3779B97F4A7C15ull) >> m_shift;
    while (keys[slot] != empty_key) slot = (slot + 1) & (capacity - 1);
    keys[slot] = m_keys[k];
    values[slot] = m_values[k];
  }
  m_keys = std::move(keys);
  m_values = std::move(values);
}

std::uint32_t ContactPersistence::KeyIndex::find_or_insert(std::uint64_t key) {
  if (2 * (m_size + 1) > m_keys.size()) grow();  // load factor at most 1/2
  const std::size_t mask = m_keys.size() - 1;
  std::size_t slot = (key * 0x9E3779B97F4A7C15ull) >> m_shift;  // Fibonacci hashing
  while (true) {
    if (m_keys[slot] == key) return m_values[slot];
    if (m_keys[slot] == empty_key) {
      m_keys[slot] = key;
      m_values[slot] = static_cast<std::uint32_t>(m_size);
      return static_cast<std::uint32_t>(m_size++);
    }
    slot = (slot + 1) & mask;
  }
}

void ContactPersistence::add(const Frame& frame) {
  std::vector<std::uint32_t> active;
  active.reserve(frame.contacts.size());
  for (std::size_t k = 0; k < frame.contacts.size(); ++k) {
    auto a = static_cast<std::uint64_t>(frame.id[frame.contacts.i[k]]);
    auto b = static_cast<std::uint64_t>(frame.id[frame.contacts.j[k]]);
    if (a > b) std::swap(a, b);
    const std::uint64_t key = (a << 32) | (b & 0xFFFFFFFFu);
    const std::uint32_t c = m_index.find_or_insert(key);
    // A pair listed twice in a frame is one contact.
    if (c >= m_last_frame.size()) m_last_frame.resize(c + 1, std::uint32_t(-1));
    if (m_last_frame[c] == m_frame_contacts.size()) continue;
    m_last_frame[c] = static_cast<std::uint32_t>(m_frame_contacts.size());
    active.push_back(c);
  }
  m_frame_contacts.push_back(std::move(active));
  m_frame_strain.push_back(frame.strain);
  m_frame_time.push_back(frame.time);
}

void ContactPersistence::compute() {
  if (m_frame_contacts.size() < 2)
    throw InputError("persistence needs at least 2 frames; got " + std::to_string(m_frame_contacts.size()));
  if (m_index.empty()) throw InputError("the trajectory has no contacts in any frame");
  // Lags need frames evenly spaced in time. A run's last frame, written at its final step, may
  // fall off the grid: the evenly spaced prefix is used and the rest counted in
  // dropped_frames(). The strain of a lag is the mean strain spacing times the lag: an engine
  // whose cell height breathes at a fixed tilt rate (LAMMPS's fix deform) spaces its frames
  // evenly in time and by a few 1e-3 unevenly in strain.
  const double time_step = m_frame_time[1] - m_frame_time[0];
  if (!(time_step > 0)) throw InputError("frames do not advance in time");
  if (!(m_frame_strain[1] > m_frame_strain[0])) throw InputError("frames do not advance in strain");
  const std::size_t frames = evenly_spaced_prefix(m_frame_time, 1e-3);
  m_dropped = m_frame_time.size() - frames;
  const double time_spacing = (m_frame_time[frames - 1] - m_frame_time[0]) / double(frames - 1);
  const double spacing = (m_frame_strain[frames - 1] - m_frame_strain[0]) / double(frames - 1);
  const std::size_t words = (frames + 63) / 64;
  const std::size_t contacts = m_index.size();
  std::vector<std::uint64_t> bits(contacts * words, 0);
  std::vector<double> active_at(frames);
  // First and last word where each contact is active: contacts live briefly, so the lag loop
  // touches only their own span instead of the whole run.
  std::vector<std::uint32_t> first_word(contacts, std::uint32_t(-1)), last_word(contacts, 0);
  for (std::size_t t = 0; t < frames; ++t) {
    active_at[t] = double(m_frame_contacts[t].size());
    const auto w = static_cast<std::uint32_t>(t / 64);
    for (std::uint32_t c : m_frame_contacts[t]) {
      bits[c * words + w] |= std::uint64_t(1) << (t % 64);
      first_word[c] = std::min(first_word[c], w);
      last_word[c] = std::max(last_word[c], w);
    }
  }
  const std::size_t max_lag = std::min(frames - 1, m_max_lag ? m_max_lag : frames / 2);
  m_lags.assign(max_lag + 1, 0.0);
  m_time_lags.assign(max_lag + 1, 0.0);
  m_values.assign(max_lag + 1, 0.0);
  std::vector<double> origins_sum(frames + 1, 0.0);  // prefix sums of |C(t)|
  for (std::size_t t = 0; t < frames; ++t) origins_sum[t + 1] = origins_sum[t] + active_at[t];
#pragma omp parallel for schedule(dynamic, 4)
  for (std::size_t lag = 0; lag <= max_lag; ++lag) {
    const std::size_t q = lag / 64, r = lag % 64;
    std::uint64_t count = 0;
    for (std::size_t c = 0; c < contacts; ++c) {
      const std::uint64_t* b = &bits[c * words];
      if (first_word[c] + q > last_word[c] + 1) continue;  // no pair of active frames this far apart
      const std::size_t end = std::min<std::size_t>(words, last_word[c] + 1);
      for (std::size_t w = first_word[c]; w + q < end + 1 && w + q < words; ++w) {
        std::uint64_t shifted = b[w + q] >> r;
        if (r && w + q + 1 < words) shifted |= b[w + q + 1] << (64 - r);
        count += static_cast<std::uint64_t>(std::popcount(b[w] & shifted));
      }
    }
    const double origins = origins_sum[frames - lag];  // contacts at t for t + lag in range
    m_values[lag] = origins > 0 ? double(count) / origins : 0.0;
    m_lags[lag] = double(lag) * spacing;
    m_time_lags[lag] = double(lag) * time_spacing;
  }
}

ExponentialFit ContactPersistence::fit(double floor) const {
  // From the first lag on, with a free amplitude A: in flowing samples P first drops within
  // a few collision times (brief collisional contacts), and D_p describes the decay after it.
  if (m_lags.size() < 2) return fit_exponential(m_lags, m_values, 0.0, 0.0, floor, false);
  return fit_exponential(m_lags, m_values, m_lags[1], m_lags.back(), floor, false);
}

ContactPersistence::Summary ContactPersistence::summary(double floor) const {
  Summary s;
  s.frames = frames();
  s.dropped_frames = m_dropped;
  s.from_strain = m_frame_strain.empty() ? NAN : m_frame_strain.front();
  s.frame_interval = m_lags.size() > 1 ? m_lags[1] : NAN;
  s.too_coarse = too_coarse();
  s.time_lags = m_time_lags;
  s.strain_lags = m_lags;
  s.values = m_values;
  s.fit = fit(floor);
  return s;
}

double collapse_difference(const ContactPersistence& reference, const ContactPersistence& other) {
  double largest = 0.0;
  const auto& x = other.strain_lags();
  const auto& y = other.values();
  if (x.empty()) return NAN;
  for (std::size_t k = 0; k < reference.strain_lags().size(); ++k) {
    const double d = reference.strain_lags()[k];
    if (d > x.back()) break;
    const std::size_t j = std::min<std::size_t>(x.size() - 1, std::upper_bound(x.begin(), x.end(), d) - x.begin());
    const std::size_t i = j == 0 ? 0 : j - 1;
    const double t = x[j] > x[i] ? (d - x[i]) / (x[j] - x[i]) : 0.0;
    largest = std::max(largest, std::abs(y[i] + t * (y[j] - y[i]) - reference.values()[k]));
  }
  return largest;
}

}  // namespace gs::analyze
