#include "clusters.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "error.hpp"

namespace gs::analyze {

BondRule parse_bond_rule(const std::string& name) {
  if (name == "contact") return BondRule::contact;
  if (name == "tensile") return BondRule::tensile;
  if (name == "lasting") return BondRule::lasting;
  throw UsageError("bond rule must be contact, tensile or lasting; got '" + name + "'");
}

const char* bond_rule_name(BondRule rule) {
  switch (rule) {
    case BondRule::contact: return "contact";
    case BondRule::tensile: return "tensile";
    case BondRule::lasting: return "lasting";
  }
  return "?";
}

ContactClusters::ContactClusters(BondRule rule, double min_duration, std::size_t tracked_size)
    : m_rule(rule), m_min_duration(min_duration), m_tracked_size(tracked_size) {
  if (!(min_duration >= 0) || !std::isfinite(min_duration))
    throw UsageError("the lasting bond's duration must be a strain >= 0; got " + show(min_duration));
  if (tracked_size < 2)
    throw UsageError("tracked clusters need at least 2 grains; got " + std::to_string(tracked_size));
}

namespace {

std::uint64_t pair_key(const Frame& frame, std::uint32_t i, std::uint32_t j) {
  std::int64_t a = frame.id[i], b = frame.id[j];
  if (a > b) std::swap(a, b);
  if (a < 0 || b > INT64_C(0xffffffff))
    throw InputError("frame at step " + std::to_string(frame.step) + ": grain id " +
                     std::to_string(a < 0 ? a : b) + " outside [0, 2^32) cannot key a contact");
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint64_t>(b);
}

}  // namespace

bool ContactClusters::bonds(const Frame& frame, std::size_t c) {
  switch (m_rule) {
    case BondRule::contact: return true;
    case BondRule::tensile: return frame.contacts.normal_force[c] < 0;
    case BondRule::lasting: {
      const std::size_t index = m_fed;
      auto [it, fresh] = m_ages.try_emplace(pair_key(frame, frame.contacts.i[c], frame.contacts.j[c]),
                                            Age{frame.strain, index});
      Age& age = it->second;
      if (!fresh && age.last + 1 != index) age.since = frame.strain;  // broken in between
      age.last = index;
      // Round-off of the stored strains must not drop a contact that lasted exactly the span.
      return frame.strain - age.since >= m_min_duration * (1 - 1e-9);
    }
  }
  return false;
}

namespace {

/// The components of the contacts c of a frame for which bonds(c) holds.
template <class Bonds>
PeriodicComponents connect(const Frame& frame, Bonds&& bonds) {
  frame.validate();
  PeriodicComponents network(frame.size());
  const ContactList& contacts = frame.contacts;
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    if (!bonds(c)) continue;
    const std::uint32_t i = contacts.i[c], j = contacts.j[c];
    network.bond(i, j, frame.box.minimum_image_shift(frame.position[j] - frame.position[i]));
  }
  network.finish();
  return network;
}

}  // namespace

std::optional<PeriodicComponents> ContactClusters::network(const Frame& frame) const {
  if (m_rule == BondRule::lasting) return std::nullopt;
  const bool tensile = m_rule == BondRule::tensile;
  return connect(frame, [&](std::size_t c) { return !tensile || frame.contacts.normal_force[c] < 0; });
}

bool ContactClusters::add(const Frame& frame) { return add(frame, network(frame)); }

void ContactClusters::check_order(const Frame& frame) const {
  if (!(frame.strain > m_last_fed))
    throw InputError("frame at step " + std::to_string(frame.step) + ": strain " +
                     show(frame.strain) + " does not follow " + show(m_last_fed));
}

void ContactClusters::prime(const Frame& frame) {
  if (m_rule != BondRule::lasting) return;
  check_order(frame);
  frame.validate();
  for (std::size_t c = 0; c < frame.contacts.size(); ++c) (void)bonds(frame, c);
  std::erase_if(m_ages, [&](const auto& entry) { return entry.second.last != m_fed; });
  if (m_fed++ == 0) m_history_from = frame.strain;
  m_last_fed = frame.strain;
}

bool ContactClusters::add(const Frame& frame, std::optional<PeriodicComponents> built) {
  check_order(frame);
  const std::size_t n = frame.size();
  if (m_fed == 0) m_history_from = frame.strain;
  if (!built) {  // lasting bonds: the ages of the contacts, frame after frame
    built = connect(frame, [&](std::size_t c) { return bonds(frame, c); });
    // Forget contacts that ended, so the table stays small.
    std::erase_if(m_ages, [&](const auto& entry) { return entry.second.last != m_fed; });
  }
  ++m_fed;
  m_last_fed = frame.strain;
  if (m_rule == BondRule::lasting && frame.strain - m_history_from < m_min_duration * (1 - 1e-9)) {
    ++m_without_history;  // a contact may have lasted longer than the frames show
    return false;
  }
  m_labels = built->labels();
  m_components = built->components();

  std::vector<double> mass(m_components.size(), 0.0);
  double total_mass = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    mass[m_labels[k]] += frame.mass[k];
    total_mass += frame.mass[k];
  }
  ClusterFrame f;
  f.strain = frame.strain;
  double weighted = 0.0, spanning = 0.0;
  for (std::size_t c = 0; c < m_components.size(); ++c) {
    const auto& comp = m_components[c];
    if (comp.size >= 2) ++f.clusters;
    f.largest = std::max<std::size_t>(f.largest, comp.size);
    weighted += mass[c] * comp.size;
    if (comp.spans_x || comp.spans_y) spanning += mass[c];
    f.percolates_x = f.percolates_x || comp.spans_x;
    f.percolates_y = f.percolates_y || comp.spans_y;
    if (m_histogram.size() <= comp.size) m_histogram.resize(comp.size + 1, 0.0);
    m_histogram[comp.size] += 1.0;
  }
  f.largest_fraction = n ? double(f.largest) / double(n) : 0.0;
  f.mass_weighted_size = total_mass > 0 ? weighted / total_mass : 0.0;
  f.percolating_fraction = total_mass > 0 ? spanning / total_mass : 0.0;
  track(frame);
  m_frames.push_back(f);
  return true;
}

void ContactClusters::track(const Frame& frame) {
  const std::size_t index = m_frames.size();  // this frame's index
  // Tracked clusters of this frame: the components of at least m_tracked_size grains.
  std::vector<std::uint32_t> tracked_of(m_components.size(), UINT32_MAX);
  std::vector<Tracked> current;
  for (std::size_t c = 0; c < m_components.size(); ++c)
    if (m_components[c].size >= m_tracked_size) {
      tracked_of[c] = static_cast<std::uint32_t>(current.size());
      current.push_back({m_components[c].size, index, frame.strain, 0.0, 0});
    }
  // Shared grains of every (current, previous) pair of tracked clusters.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> shared;
  std::unordered_map<std::int64_t, std::uint32_t> cluster_of;
  for (std::size_t k = 0; k < frame.size(); ++k) {
    const std::uint32_t t = tracked_of[m_labels[k]];
    if (t == UINT32_MAX) continue;
    cluster_of[frame.id[k]] = t;
    const auto p = m_previous_cluster.find(frame.id[k]);
    if (p != m_previous_cluster.end()) ++shared[{t, p->second}];
  }
  std::vector<bool> continued(m_previous.size(), false);
  for (const auto& [pair, common] : shared) {
    const auto [c, p] = pair;
    const double jaccard = double(common) / double(current[c].size + m_previous[p].size - common);
    if (!(jaccard > 0.5)) continue;
    continued[p] = true;
    current[c].birth_frame = m_previous[p].birth_frame;
    current[c].birth_strain = m_previous[p].birth_strain;
    current[c].size_sum = m_previous[p].size_sum;
    current[c].seen = m_previous[p].seen;
  }
  for (std::size_t p = 0; p < m_previous.size(); ++p) {
    m_followed += m_previous[p].size;
    if (continued[p]) {
      m_survived += m_previous[p].size;
      continue;
    }
    const Tracked& dead = m_previous[p];
    if (dead.birth_frame == 0) {  // born before the first frame analysed: unknown lifetime
      ++m_lifetimes.censored;
      continue;
    }
    const double life = frame.strain - dead.birth_strain;
    const double mean_size = dead.size_sum / double(dead.seen);
    ++m_lifetimes.completed;
    m_lifetime_sum += life;
    m_weighted_sum += mean_size * life;
    m_weight += mean_size;
    m_lifetimes.longest = std::max(m_lifetimes.longest, life);
  }
  for (auto& t : current) {
    t.size_sum += t.size;
    ++t.seen;
  }
  m_previous = std::move(current);
  m_previous_cluster = std::move(cluster_of);
}

void ContactClusters::finish() {
  m_lifetimes.censored += m_previous.size();
  m_previous.clear();
  m_previous_cluster.clear();
  m_lifetimes.mean = m_lifetimes.completed ? m_lifetime_sum / double(m_lifetimes.completed) : NAN;
  m_lifetimes.size_weighted_mean = m_weight > 0 ? m_weighted_sum / m_weight : NAN;
  m_lifetimes.survival_per_frame = m_followed > 0 ? m_survived / m_followed : NAN;
}

VoidRegions::VoidRegions(double threshold) : m_threshold(threshold) {
  if (!(threshold > 0 && threshold < 1))
    throw UsageError("void threshold must be a local solid fraction in (0, 1); got " + show(threshold));
}

VoidRegions::Found VoidRegions::find(const Frame& frame, const RadicalTessellation& tessellation) const {
  const std::size_t n = frame.size();
  const auto& nu = tessellation.solid_fractions();
  const auto& area = tessellation.areas();
  if (nu.size() != n)
    throw InputError("frame at step " + std::to_string(frame.step) +
                     ": the tessellation is not of this frame");
  // Hidden grains (empty cells, ν_i = 0) have no area to add and no edge to join through.
  auto is_void = [&](std::size_t k) { return area[k] > 0 && nu[k] < m_threshold; };
  PeriodicComponents network(n);
  for (const auto& e : tessellation.neighbours(frame))
    if (is_void(e.first) && is_void(e.second)) network.bond(e.first, e.second, e.shift);
  network.finish();
  const auto& components = network.components();
  std::vector<double> void_area(components.size(), 0.0);
  std::vector<bool> has_void(components.size(), false);
  Found found;
  found.labels.assign(n, UINT32_MAX);
  for (std::size_t k = 0; k < n; ++k)
    if (is_void(k)) {
      void_area[network.labels()[k]] += area[k];
      has_void[network.labels()[k]] = true;
    }
  VoidFrame& f = found.frame;
  f.strain = frame.strain;
  std::vector<std::uint32_t> renumber(components.size(), UINT32_MAX);
  double total = 0.0;
  for (std::size_t c = 0; c < components.size(); ++c) {
    if (!has_void[c]) continue;
    renumber[c] = static_cast<std::uint32_t>(f.voids++);
    total += void_area[c];
    found.areas.push_back(void_area[c]);
    f.largest_area = std::max(f.largest_area, void_area[c]);
    f.spans_x = f.spans_x || components[c].spans_x;
    f.spans_y = f.spans_y || components[c].spans_y;
  }
  for (std::size_t k = 0; k < n; ++k)
    if (is_void(k)) found.labels[k] = renumber[network.labels()[k]];
  f.void_fraction = total / frame.box.area();
  f.largest_fraction = f.largest_area / frame.box.area();
  return found;
}

void VoidRegions::add(Found found) {
  m_frames.push_back(found.frame);
  m_areas.insert(m_areas.end(), found.areas.begin(), found.areas.end());
  m_labels = std::move(found.labels);
}

namespace {

double fraction_true(const std::vector<bool>& flags) {
  if (flags.empty()) return NAN;
  return double(std::count(flags.begin(), flags.end(), true)) / double(flags.size());
}

/// Histogram of positive values on bins whose edges grow by a factor 2 from `first`, counts
/// divided by `per`.
void log_histogram(const std::vector<double>& values, double first, double per,
                   std::vector<double>& edges, std::vector<double>& counts) {
  edges = {first};
  counts.clear();
  const double top = values.empty() ? first : *std::max_element(values.begin(), values.end());
  while (edges.back() <= top) edges.push_back(2 * edges.back());
  if (edges.size() < 2) edges.push_back(2 * first);
  counts.assign(edges.size() - 1, 0.0);
  for (double v : values) {
    if (v < first) continue;
    const auto k = std::upper_bound(edges.begin(), edges.end(), v) - edges.begin() - 1;
    counts[std::min<std::size_t>(k, counts.size() - 1)] += 1.0 / per;
  }
}

}  // namespace

std::vector<std::string> ClusterSummary::without_plateau() const {
  std::vector<std::string> names;
  const std::pair<const char*, const Estimate*> measures[] = {{"mass-weighted size", &mass_weighted_size},
                                                              {"largest fraction", &largest_fraction},
                                                              {"clusters per frame", &clusters_per_frame},
                                                              {"spanning mass fraction", &percolating_mass_fraction}};
  for (const auto& [name, e] : measures)
    if (!e->plateau) names.emplace_back(name);
  return names;
}

ClusterSummary ContactClusters::summary() const {
  if (m_frames.empty()) throw InputError("no frame of clusters counted");
  ClusterSummary s;
  s.frames = m_frames.size();
  s.frames_without_history = m_without_history;
  s.from_strain = m_frames.front().strain;
  s.to_strain = m_frames.back().strain;
  const double per = double(m_frames.size());
  s.frame_interval = m_frames.size() > 1 ? (s.to_strain - s.from_strain) / (per - 1) : NAN;
  std::vector<double> spanning, count;
  std::vector<bool> px, py;
  for (const auto& f : m_frames) {
    s.strain.push_back(f.strain);
    s.mass_weighted_size_per_frame.push_back(f.mass_weighted_size);
    s.largest_fraction_per_frame.push_back(f.largest_fraction);
    spanning.push_back(f.percolating_fraction);
    count.push_back(double(f.clusters));
    px.push_back(f.percolates_x);
    py.push_back(f.percolates_y);
  }
  s.mass_weighted_size = block_average(s.mass_weighted_size_per_frame);
  s.largest_fraction = block_average(s.largest_fraction_per_frame);
  s.clusters_per_frame = block_average(count);
  s.percolating_mass_fraction = block_average(spanning);
  s.percolates_x = fraction_true(px);
  s.percolates_y = fraction_true(py);
  for (std::size_t size = 1; size < m_histogram.size(); ++size)
    if (m_histogram[size] > 0) {
      s.sizes.push_back(double(size));
      s.clusters_per_frame_of_size.push_back(m_histogram[size] / per);
    }
  s.lifetime = m_lifetimes;
  return s;
}

VoidSummary VoidRegions::summary() const {
  VoidSummary s;
  s.threshold = m_threshold;
  std::vector<double> largest, count;
  std::vector<bool> vx, vy;
  for (const auto& f : m_frames) {
    s.void_fraction_per_frame.push_back(f.void_fraction);
    largest.push_back(f.largest_area);
    count.push_back(double(f.voids));
    vx.push_back(f.spans_x);
    vy.push_back(f.spans_y);
  }
  s.void_fraction = block_average(s.void_fraction_per_frame);
  s.largest_area = block_average(largest);
  s.voids_per_frame = block_average(count);
  s.spans_x = fraction_true(vx);
  s.spans_y = fraction_true(vy);
  log_histogram(m_areas, 0.125, double(m_frames.size()), s.area_edges, s.voids_per_frame_of_area);
  return s;
}

}  // namespace gs::analyze
