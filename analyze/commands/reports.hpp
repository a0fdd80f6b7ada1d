// The JSON reports of the gs-analyze commands, one builder a report, so that a command and
// `gs-analyze all` write the same bytes for the same analysis.
#pragma once

#include <string>

#include "clusters.hpp"
#include "correlation.hpp"
#include "fields.hpp"
#include "json.hpp"
#include "motion.hpp"
#include "network.hpp"
#include "persistence.hpp"
#include "profile.hpp"
#include "statistics.hpp"
#include "tessellation.hpp"

namespace gs::analyze {

Json estimate_json(const Estimate& e);
/// An anisotropy's estimate with its direction (degrees).
Json anisotropy_json(const Estimate& a, double direction);
/// An exponential fit (L_c, D_p): scale and error null when it does not hold.
Json fit_json(const ExponentialFit& f);

/// The warning (one line, newline-ended) for the measures whose blocking error reached no
/// plateau (Estimate::plateau); empty when every one did.
std::string no_plateau_warning(const std::string& source, const std::string& what,
                               const std::vector<std::string>& names);

Json tessellate_json(const TessellationSummary& t);
/// `frames_from`: where the frames start and why (AnalysisStart::basis); `method` as given.
Json correlate_json(const LocalSolidFractionCorrelation::Summary& s, const std::string& frames_from,
                    const std::string& method);
/// One run of `persistence --json` (its "runs" array).
Json persistence_json(const std::string& source, const ContactPersistence::Summary& s, const std::string& frames_from);
/// gs-analyze fields --json: the grid, the integral check, the maps' means and their profiles
/// across the cell (CoarseGrainedFields::Maps::across); `output` the HDF5 file of the maps.
Json fields_json(const std::string& source, const CoarseGrainedFields::Maps& m, const std::string& basis,
                 const std::string& output);
Json motion_json(const std::string& source, const GrainMotion::Summary& s, const std::string& frames_from);
Json profile_json(const std::string& source, const FlowProfile& flow, double start, double rate);
/// With `labels`, the last frame's cluster (and void) of each grain; regions null without voids.
Json clusters_json(const std::string& source, const ContactClusters& clusters, const ClusterSummary& s,
                   const VoidRegions* regions, bool labels);

/// What the network command reports beside the analysis's summary.
struct NetworkRun {
  std::string source, frames_from, friction_law;
  std::size_t frames_without_contacts = 0;
  bool normal_only = false;
};
Json network_json(const NetworkRun& run, const NetworkAnalysis& analysis, const NetworkAnalysis::Summary& s,
                  bool per_frame);

}  // namespace gs::analyze
