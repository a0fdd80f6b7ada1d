// Agglomerates and voids (Rognon et al. §4, Fig. 1b): clusters as connected components of the
// contact network, voids as connected regions of loose power cells; both with their
// percolation through the Lees–Edwards cell (docs/structure.md).
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "frame.hpp"
#include "periodic_components.hpp"
#include "statistics.hpp"
#include "tessellation.hpp"

namespace gs::analyze {

/// Which contacts bond two grains into one cluster.
enum class BondRule {
  contact,  ///< every contact of the list
  tensile,  ///< only contacts pulled together by cohesion: f_n < 0
  lasting,  ///< contacts present in every frame over at least a given strain
};
/// "contact", "tensile" or "lasting"; throws UsageError otherwise.
BondRule parse_bond_rule(const std::string& name);
const char* bond_rule_name(BondRule rule);

/// One frame's clusters. Every grain belongs to a cluster; a grain without bonds is a cluster
/// of size 1.
struct ClusterFrame {
  double strain = 0.0;
  std::size_t clusters = 0;   ///< clusters of at least 2 grains
  std::size_t largest = 0;    ///< grains in the largest cluster
  double largest_fraction = 0.0;     ///< largest / N
  double mass_weighted_size = 0.0;   ///< Σ_c M_c s_c / Σ_c M_c: the size, in grains, of the
                                     ///< cluster of a grain drawn in proportion to its mass
  double percolating_fraction = 0.0; ///< mass fraction in clusters that span the cell
  bool percolates_x = false;  ///< some cluster spans the cell along the flow (x)
  bool percolates_y = false;  ///< some cluster spans the cell across it (y, through δ)
};

/// Lifetimes of the clusters of at least `tracked_size` grains, followed from frame to frame:
/// a cluster continues one of the previous frame when they share more than half of their
/// union of grains (by id; Jaccard index > 1/2, which makes the match unique both ways). Its
/// lifetime is the strain from the first frame it appears in to the first frame it no longer
/// does, so it is resolved to one frame interval. Clusters present in the first or the last
/// frame analysed are censored (their lifetime is unknown) and only counted.
struct ClusterLifetimes {
  std::size_t completed = 0;
  std::size_t censored = 0;
  double mean = 0.0;                 ///< mean lifetime (strain) of the completed ones
  double size_weighted_mean = 0.0;   ///< weighted by their mean size over their life
  double longest = 0.0;
  /// Fraction of the grains of tracked clusters whose cluster continues into the next frame.
  double survival_per_frame = 0.0;
};

/// The clusters of a run over the frames counted (ContactClusters::summary): block-average
/// estimates of the per-frame measures (statistics.hpp), the fraction of the frames in which a
/// cluster spans the cell in x and in y, the number of clusters of each size per frame (the
/// sizes that occur), the lifetimes, and the per-frame series.
struct ClusterSummary {
  std::size_t frames = 0, frames_without_history = 0;
  double from_strain = NAN, to_strain = NAN;
  double frame_interval = NAN;  ///< mean strain between counted frames (NaN for one frame)
  Estimate mass_weighted_size, largest_fraction, clusters_per_frame, percolating_mass_fraction;
  double percolates_x = NAN, percolates_y = NAN;
  std::vector<double> sizes, clusters_per_frame_of_size;
  ClusterLifetimes lifetime;
  std::vector<double> strain, largest_fraction_per_frame, mass_weighted_size_per_frame;
  /// The measures whose blocking error reached no plateau (Estimate::plateau): read their
  /// errors as lower bounds.
  std::vector<std::string> without_plateau() const;
};

/// Clusters of the contact network of a run, frame by frame (freud-like: configure in the
/// constructor, add() each frame in order of strain, finish(), then summary() or read).
class ContactClusters {
 public:
  /// min_duration: for BondRule::lasting, the strain over which a contact must have been present
  /// (in consecutive frames) to bond. Throws UsageError for a negative or non-finite duration or
  /// tracked_size < 2.
  explicit ContactClusters(BondRule rule, double min_duration = 0.0, std::size_t tracked_size = 10);

  /// Frames must come in increasing strain; grains are matched across frames by id.
  ///
  /// Lasting bonds need the frames of the `duration` before a frame: a contact seen first in the
  /// first frame fed may be older. Frames before an analysis's start are therefore fed with
  /// prime() (their contacts' ages only, no statistics), and a frame added less than the
  /// duration after the first frame fed is not counted either (frames_without_history): its
  /// grains would all look free. add() returns whether the frame was counted.
  bool add(const Frame& frame);
  /// Feeds a frame before the analysis's start to the lasting bonds' ages (other rules: nothing).
  void prime(const Frame& frame);
  /// Frames added but not counted, for want of a duration of history before them.
  std::size_t frames_without_history() const { return m_without_history; }
  /// The contact network of a frame for the rules that need no history (contact, tensile):
  /// the part of add() that frames can take in parallel (thread-safe). For `lasting` it is
  /// empty and add() builds it, in order.
  std::optional<PeriodicComponents> network(const Frame& frame) const;
  /// add() with the network of that frame from network().
  bool add(const Frame& frame, std::optional<PeriodicComponents> network);
  /// Ends the lifetime tracking (clusters still alive are censored).
  void finish();

  const std::vector<ClusterFrame>& frames() const { return m_frames; }
  /// Cluster of each grain in the last frame added, and that frame's components.
  const std::vector<std::uint32_t>& labels() const { return m_labels; }
  const std::vector<PeriodicComponents::Component>& components() const { return m_components; }
  /// Number of clusters of each size s (index s), summed over the frames.
  const std::vector<double>& size_histogram() const { return m_histogram; }
  const ClusterLifetimes& lifetimes() const { return m_lifetimes; }
  BondRule rule() const { return m_rule; }
  double min_duration() const { return m_min_duration; }
  std::size_t tracked_size() const { return m_tracked_size; }
  /// The summary over the frames counted, after finish(); InputError when none was counted.
  ClusterSummary summary() const;

 private:
  bool bonds(const Frame& frame, std::size_t c);
  void track(const Frame& frame);
  /// Checks that `frame` follows the last frame fed.
  void check_order(const Frame& frame) const;

  BondRule m_rule;
  double m_min_duration;
  std::size_t m_tracked_size;
  /// lasting: per contact (ids), the strain of the first of the consecutive frames it is in
  /// and the index of the last frame it was seen in.
  struct Age {
    double since;
    std::size_t last;
  };
  std::unordered_map<std::uint64_t, Age> m_ages;
  /// Frames fed (primed or added): the index of the next one; the strains of the first and
  /// the last fed.
  std::size_t m_fed = 0, m_without_history = 0;
  double m_history_from = NAN, m_last_fed = -INFINITY;
  std::vector<ClusterFrame> m_frames;
  std::vector<std::uint32_t> m_labels;
  std::vector<PeriodicComponents::Component> m_components;
  std::vector<double> m_histogram;

  // Tracking state of the previous frame: cluster of each grain id (UINT32_MAX when not
  // tracked), and per tracked cluster its birth frame, birth strain and summed size.
  struct Tracked {
    std::uint32_t size;
    std::size_t birth_frame;
    double birth_strain;
    double size_sum;    ///< Σ sizes over the frames of its life
    std::size_t seen;   ///< frames of its life
  };
  std::unordered_map<std::int64_t, std::uint32_t> m_previous_cluster;
  std::vector<Tracked> m_previous;
  double m_survived = 0.0, m_followed = 0.0;
  double m_lifetime_sum = 0.0, m_weighted_sum = 0.0, m_weight = 0.0;
  ClusterLifetimes m_lifetimes;
};

/// One frame's voids: connected regions of power cells whose local solid fraction ν_i is below
/// a threshold, joined across shared cell edges (and so across the cell's boundaries).
struct VoidFrame {
  double strain = 0.0;
  std::size_t voids = 0;
  double void_fraction = 0.0;    ///< Σ areas of the void cells / (L H)
  double largest_area = 0.0;     ///< d²
  double largest_fraction = 0.0; ///< of L H
  bool spans_x = false;          ///< a void layer along the whole flow direction: a fracture
  bool spans_y = false;
};

/// The voids of a run over its frames (VoidRegions::summary): block-average estimates of the
/// per-frame measures, the fraction of the frames with a void layer spanning the cell in x
/// and in y, the voids per frame by area on bins whose edges double from 1/8 d², and the
/// per-frame void fraction.
struct VoidSummary {
  double threshold = NAN;
  Estimate void_fraction, largest_area, voids_per_frame;
  double spans_x = NAN, spans_y = NAN;
  std::vector<double> area_edges, voids_per_frame_of_area;
  std::vector<double> void_fraction_per_frame;
};

class VoidRegions {
 public:
  /// Throws UsageError unless 0 < threshold < 1.
  explicit VoidRegions(double threshold);
  /// One frame's voids: the frame's figures, the area of each void and each grain's void.
  struct Found {
    VoidFrame frame;
    std::vector<double> areas;
    std::vector<std::uint32_t> labels;
  };
  /// The voids of a frame; the tessellation must have been computed on it. Thread-safe.
  Found find(const Frame& frame, const RadicalTessellation& tessellation) const;
  /// Adds one frame's voids (frames in order).
  void add(Found found);
  void add(const Frame& frame, const RadicalTessellation& tessellation) { add(find(frame, tessellation)); }

  double threshold() const { return m_threshold; }
  const std::vector<VoidFrame>& frames() const { return m_frames; }
  /// Area (d²) of every void of every frame added.
  const std::vector<double>& areas() const { return m_areas; }
  /// Void of each grain's cell in the last frame (UINT32_MAX: not a void cell).
  const std::vector<std::uint32_t>& labels() const { return m_labels; }
  /// The summary over the frames added (none: empty estimates and NaN fractions).
  VoidSummary summary() const;

 private:
  double m_threshold;
  std::vector<VoidFrame> m_frames;
  std::vector<double> m_areas;
  std::vector<std::uint32_t> m_labels;
};

}  // namespace gs::analyze
