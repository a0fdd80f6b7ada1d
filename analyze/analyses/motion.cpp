#include "motion.hpp"

#include <algorithm>
#include <numeric>
#include <span>

#include "error.hpp"
#include "pair_search.hpp"

namespace gs::analyze {

AffineFlow parse_affine_flow(const std::string& name) {
  if (name == "imposed") return AffineFlow::imposed;
  if (name == "measured") return AffineFlow::measured;
  if (name == "none") return AffineFlow::none;
  throw UsageError("--affine: '" + name + "' is not imposed, measured or none");
}

const char* affine_flow_name(AffineFlow flow) {
  switch (flow) {
    case AffineFlow::imposed: return "imposed";
    case AffineFlow::measured: return "measured";
    case AffineFlow::none: return "none";
  }
  return "?";
}

// --- unwrapped centres ------------------------------------------------------------------------

std::vector<Vec2> UnwrappedFrames::in_cell(std::size_t f) const {
  std::vector<Vec2> out(m_position.begin() + static_cast<std::ptrdiff_t>(f * m_grains),
                        m_position.begin() + static_cast<std::ptrdiff_t>((f + 1) * m_grains));
  for (Vec2& r : out) m_boxes[f].wrap(r);
  return out;
}

Vec2 affine_image(const UnwrappedFrames& frames, std::size_t a, std::size_t b, Vec2 r) {
  const double ha = frames.box(a).height(), hb = frames.box(b).height();
  return {r.x + (r.y / ha - 0.5) * (frames.offset()[b] - frames.offset()[a]), r.y * hb / ha};
}

void UnwrappedFrames::add(const Frame& frame) {
  const std::string where = "frame at step " + std::to_string(frame.step) + " (strain " + show(frame.strain) + ")";
  const std::size_t f = m_strain.size();
  if (f == 0) {
    m_grains = frame.size();
    m_ids = frame.id;
    m_reconstructed = frame.image.empty();
    m_offset.push_back(frame.box.offset());
  } else {
    if (frame.box.length() != m_boxes.front().length())
      throw InputError(where + ": the cell length changed from " + show(m_boxes.front().length()) + " to " +
                       show(frame.box.length()) + " (a Lees-Edwards cell keeps L)");
    if (frame.size() != m_grains || frame.id != m_ids)
      throw InputError(where + ": other grains than the first frame's (" + std::to_string(frame.size()) + " against " +
                       std::to_string(m_grains) + "): motion follows the same grains");
    if (frame.image.empty() != m_reconstructed)
      throw InputError(where + (m_reconstructed ? " has" : " lacks") + " image counts, unlike the first frame");
    if (!(frame.strain > m_strain.back()))
      throw InputError(where + ": strain " + show(frame.strain) + " does not follow " + show(m_strain.back()));
    // δ's change, unwrapped: of the changes that differ by multiples of L, the one nearest what
    // the strain gives (∫γ̇ H dt ≈ Δγ (H_a + H_b)/2).
    const Box& before = m_boxes.back();
    const double predicted = (frame.strain - m_strain.back()) * 0.5 * (frame.box.height() + before.height());
    const double raw = frame.box.offset() - before.offset();
    const double change = offset_change(raw, predicted, before.length());
    if (!std::isfinite(change))
      throw InputError(where + ": the Lees-Edwards offset moved by " + show(raw) + " (modulo L) where the strain moves it by " +
                       show(predicted) + ": frames too sparse to follow the cell");
    m_offset.push_back(m_offset.back() + change);
  }
  m_strain.push_back(frame.strain);
  m_boxes.push_back(frame.box);
  m_position.resize((f + 1) * m_grains);
  Vec2* here = &m_position[f * m_grains];
  if (!m_reconstructed || f == 0) {
    for (std::size_t k = 0; k < m_grains; ++k) here[k] = m_reconstructed ? frame.position[k] : frame.unwrapped(k);
    return;
  }
  // Reconstruction: the image of each centre nearest where the mean flow takes it.
  const double limit = 0.25 * std::min(frame.box.length(), frame.box.height());
  for (std::size_t k = 0; k < m_grains; ++k) {
    const Vec2 expected = affine_image(*this, f - 1, f, at(f - 1, k));
    const Vec2 step = frame.box.minimum_image(frame.position[k] - expected);
    const double length = std::sqrt(norm2(step));
    m_largest_step = std::max(m_largest_step, length);
    if (!(length < limit))
      throw InputError(where + ": grain id " + std::to_string(m_ids[k]) + " moved " + show(length) +
                       " d about the mean flow since the frame before, too far (a quarter of the cell, " +
                       show(limit) + " d) to reconstruct its image counts: frames too sparse");
    here[k] = expected + step;
  }
}

// --- mean-square displacement and D_yy --------------------------------------------------------

GrainMotion::GrainMotion(Options o) : m_o(o) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0) || !std::isfinite(v)) throw UsageError(std::string(name) + " must be a positive number; got " + show(v));
  };
  positive(o.max_lag, "--max-lag");
  positive(o.fit_to, "--fit-to");
  positive(o.window, "--window");
  positive(o.cutoff, "--cutoff");
  positive(o.reach, "--reach");
  positive(o.bin, "--bin");
  if (!(o.fit_from >= 0) || !(o.fit_from < o.fit_to))
    throw UsageError("--fit-from must lie in [0, --fit-to); got " + show(o.fit_from) + " and " + show(o.fit_to));
  if (o.fit_to > o.max_lag * (1 + 1e-9))
    throw UsageError("--fit-to (" + show(o.fit_to) + ") beyond --max-lag (" + show(o.max_lag) + ")");
  if (o.reach / o.bin > 1e5) throw UsageError("--reach / --bin gives more than 10^5 bins");
  if (!(o.origin_every >= 0) || !std::isfinite(o.origin_every))
    throw UsageError("--origin-every must be >= 0 (0: every frame); got " + show(o.origin_every));
}

namespace {

/// The displacements of every grain from frame a to b about the flow, their mean removed
/// (the packing's drift as a whole), for none as they are.
void displacements(const UnwrappedFrames& u, std::size_t a, std::size_t b, AffineFlow flow, std::vector<Vec2>& out) {
  const std::size_t n = u.grains();
  out.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 r = u.at(a, k);
    out[k] = u.at(b, k) - (flow == AffineFlow::none ? r : affine_image(u, a, b, r));
  }
  if (flow == AffineFlow::none) return;
  if (flow == AffineFlow::measured) {
    // x displacement about the best line c + m s of s = y/H_a (added back to the imposed one).
    double ss = 0, sx = 0, sss = 0, ssx = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const double s = u.at(a, k).y / u.box(a).height(), x = out[k].x;
      ss += s; sx += x; sss += s * s; ssx += s * x;
    }
    const double m = (n * ssx - ss * sx) / (n * sss - ss * ss), c = (sx - m * ss) / n;
    for (std::size_t k = 0; k < n; ++k) out[k].x -= c + m * u.at(a, k).y / u.box(a).height();
  }
  Vec2 mean{0, 0};
  for (const Vec2& v : out) mean += v;
  mean = mean * (1.0 / static_cast<double>(n));
  for (Vec2& v : out) v -= mean;
}

}  // namespace

void GrainMotion::compute(const UnwrappedFrames& frames) {
  if (frames.frames() < 3) throw InputError("motion needs at least 3 frames; got " + std::to_string(frames.frames()));
  // Evenly spaced in strain, to 1 % (a run's last frame off the spacing is left out).
  const std::size_t used = evenly_spaced_prefix(frames.strain(), 0.01);
  const double interval = frames.strain()[1] - frames.strain()[0];
  Summary& s = m_summary;
  s = Summary{};
  s.flow = affine_flow_name(m_o.flow);
  s.frames = used;
  s.grains = frames.grains();
  s.from_strain = frames.strain()[0];
  s.frame_interval = interval;
  s.reconstructed = frames.reconstructed();
  s.largest_step = frames.largest_step();
  const auto interval_frames = static_cast<std::size_t>(std::nearbyint(m_o.window / interval));
  if (interval_frames < 1 || std::abs(interval_frames * interval - m_o.window) > 0.05 * m_o.window)
    throw InputError("frames every " + show(interval) + " of strain: the D2min window " + show(m_o.window) +
                     " is not a whole number of frame intervals (write frames at least every " + show(m_o.window) +
                     ", or give --window as a multiple of " + show(interval) + ")");
  mean_square(frames, used);
  nonaffine(frames, interval_frames);
  correlate(frames);
}

void GrainMotion::mean_square(const UnwrappedFrames& frames, std::size_t used) {
  Summary& s = m_summary;
  const double interval = s.frame_interval;
  const std::size_t max_lag = std::min(used - 1, static_cast<std::size_t>(std::floor(m_o.max_lag / interval + 0.05)));
  // Frames lie whole steps apart (1.002 frame intervals is one): lags to 5 % of an interval.
  const auto lag_from = static_cast<std::size_t>(std::ceil(m_o.fit_from / interval - 0.05));
  const auto lag_to = static_cast<std::size_t>(std::floor(m_o.fit_to / interval + 0.05));
  const std::size_t fit_from = std::max<std::size_t>(lag_from, 1);
  if (lag_to > max_lag || lag_to < fit_from + 2)
    throw InputError("frames every " + show(interval) + " of strain over " + show(interval * (used - 1)) +
                     ": the D_yy fit range [" + show(m_o.fit_from) + ", " + show(m_o.fit_to) +
                     "] holds fewer than 3 lags the run reaches (give a longer run, denser frames or --fit-to)");
  const std::size_t every =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::nearbyint(m_o.origin_every / interval)));
  // msd[a][k]: per-grain mean of u_y² (and u_x²) from origin a over lag k.
  std::vector<std::vector<double>> msd_y(used), msd_x(used);
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t a = 0; a < used - 1; a += every) {
    std::vector<Vec2> u;
    const std::size_t lags = std::min(max_lag, used - 1 - a);
    msd_y[a].resize(lags + 1, 0.0);
    msd_x[a].resize(lags + 1, 0.0);
    for (std::size_t k = 1; k <= lags; ++k) {
      displacements(frames, a, a + k, m_o.flow, u);
      double sy = 0, sx = 0;
      for (const Vec2& v : u) {
        sy += v.y * v.y;
        sx += v.x * v.x;
      }
      msd_y[a][k] = sy / static_cast<double>(u.size());
      msd_x[a][k] = sx / static_cast<double>(u.size());
    }
  }
  s.lags.assign(max_lag + 1, 0.0);
  s.msd_y.assign(max_lag + 1, 0.0);
  s.msd_x.assign(max_lag + 1, 0.0);
  for (std::size_t k = 1; k <= max_lag; ++k) {
    std::size_t count = 0;
    for (std::size_t a = 0; a + k < used; a += every, ++count) {
      s.msd_y[k] += msd_y[a][k];
      s.msd_x[k] += msd_x[a][k];
    }
    s.lags[k] = k * interval;
    s.msd_y[k] /= static_cast<double>(count);
    s.msd_x[k] /= static_cast<double>(count);
  }
  // D_yy of each origin that reaches the whole fit range: half the least-squares slope.
  std::vector<double> per_origin;
  std::vector<std::size_t> origin;
  for (std::size_t a = 0; a + lag_to < used; a += every) {
    origin.push_back(a);
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = static_cast<double>(lag_to - fit_from + 1);
    for (std::size_t k = fit_from; k <= lag_to; ++k) {
      const double x = k * interval, y = msd_y[a][k];
      sx += x; sy += y; sxx += x * x; sxy += x * y;
    }
    per_origin.push_back(0.5 * (n * sxy - sx * sy) / (n * sxx - sx * sx));
  }
  // The error: blocking (block_average), or, when larger, the scatter of the means over
  // segments of origins 2 fit_to long, which the slopes of one segment hardly share.
  const Estimate d = block_average(per_origin);
  s.diffusion = d.mean;
  s.diffusion_error = d.error;
  const std::size_t segment = 2 * lag_to;
  std::vector<double> sums((origin.back() / segment) + 1, 0.0), counts(sums.size(), 0.0);
  for (std::size_t k = 0; k < origin.size(); ++k) {
    sums[origin[k] / segment] += per_origin[k];
    counts[origin[k] / segment] += 1;
  }
  std::vector<double> means;
  for (std::size_t b = 0; b < sums.size(); ++b)
    if (counts[b] >= 0.5 * counts[0]) means.push_back(sums[b] / counts[b]);  // a short last one left out
  if (means.size() >= 2) {
    double mean = 0, var = 0;
    for (double m : means) mean += m / means.size();
    for (double m : means) var += (m - mean) * (m - mean) / (means.size() - 1);
    s.diffusion_error = std::max(s.diffusion_error, std::sqrt(var / means.size()));
  }
  s.diffusion_blocks = means.size();
  // Fewer than 8 origins and one segment: no error bar to give (block_average needs 8 blocks).
  if (per_origin.size() < 8 && means.size() < 2) s.diffusion_error = NAN;
  s.fit_from = fit_from * interval;
  s.fit_to = lag_to * interval;
  s.fit_lags = lag_to - fit_from + 1;
  // How straight MSD_y is over the fit range: the slope of its second half over its first's.
  const auto slope = [&](std::size_t from, std::size_t to) {
    return (s.msd_y[to] - s.msd_y[from]) / (s.lags[to] - s.lags[from]);
  };
  const std::size_t middle = (fit_from + lag_to) / 2;
  s.diffusion_linearity = slope(middle, lag_to) / slope(fit_from, middle);
  s.origins = per_origin.size();
}

// --- D²min ------------------------------------------------------------------------------------

std::vector<GrainMotion::Residual> GrainMotion::residuals(const UnwrappedFrames& frames, std::size_t a,
                                                          std::size_t b) const {
  const std::size_t n = frames.grains();
  const Box& box = frames.box(a);
  // Separations at a through the minimum image, d0 = r_u,j − r_u,i + S with S a lattice
  // translation of a (s_x a + s_y b); at b the same image: S with its s_y rows moved as the
  // lattice moved, b_u(b) − b_u(a), plus the two grains' unwrapped displacements.
  const std::vector<Vec2> wrapped = frames.in_cell(a);
  const Vec2 row_motion{frames.offset()[b] - frames.offset()[a], frames.box(b).height() - box.height()};
  // The pairs within the cutoff, then each grain's (d0, d1) in one array (counted first).
  struct Pair { std::uint32_t i, j; Vec2 d0, d1; };
  std::vector<Pair> pairs;
  const double cut2 = m_o.cutoff * m_o.cutoff;
  CellPairs grid(box, wrapped, m_o.cutoff);
  const auto& order = grid.order();
  grid.for_each(box, [&](std::uint32_t p, std::uint32_t q) {
    const std::size_t i = order[p], j = order[q];
    const Vec2 d0 = box.minimum_image(wrapped[j] - wrapped[i]);
    if (norm2(d0) >= cut2) return;
    const Vec2 translation = d0 - (frames.at(a, j) - frames.at(a, i));
    const double rows = std::nearbyint(translation.y / box.height());
    const Vec2 d1 = d0 + (frames.at(b, j) - frames.at(a, j)) - (frames.at(b, i) - frames.at(a, i)) + rows * row_motion;
    pairs.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j), d0, d1});
  });
  std::vector<std::size_t> start(n + 1, 0);
  for (const Pair& p : pairs) ++start[p.i + 1], ++start[p.j + 1];
  for (std::size_t k = 0; k < n; ++k) start[k + 1] += start[k];
  std::vector<std::pair<Vec2, Vec2>> separations(start[n]);
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (const Pair& p : pairs) {
    separations[fill[p.i]++] = {p.d0, p.d1};
    separations[fill[p.j]++] = {-1.0 * p.d0, -1.0 * p.d1};
  }
  std::vector<Residual> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::span<const std::pair<Vec2, Vec2>> mine(separations.data() + start[i], start[i + 1] - start[i]);
    out[i].neighbours = mine.size();
    if (mine.size() < 3) continue;
    // X = Y Z⁻¹, Y = Σ d1 d0ᵀ, Z = Σ d0 d0ᵀ; then the residual summed directly.
    double zxx = 0, zxy = 0, zyy = 0, yxx = 0, yxy = 0, yyx = 0, yyy = 0;
    for (const auto& [d0, d1] : mine) {
      zxx += d0.x * d0.x; zxy += d0.x * d0.y; zyy += d0.y * d0.y;
      yxx += d1.x * d0.x; yxy += d1.x * d0.y; yyx += d1.y * d0.x; yyy += d1.y * d0.y;
    }
    const double det = zxx * zyy - zxy * zxy;
    if (!(det > 1e-12 * (zxx + zyy) * (zxx + zyy))) continue;  // neighbours on a line
    const double ixx = zyy / det, ixy = -zxy / det, iyy = zxx / det;
    const double xxx = yxx * ixx + yxy * ixy, xxy = yxx * ixy + yxy * iyy;
    const double xyx = yyx * ixx + yyy * ixy, xyy = yyx * ixy + yyy * iyy;
    double d2 = 0;
    for (const auto& [d0, d1] : mine) {
      const Vec2 r{d1.x - (xxx * d0.x + xxy * d0.y), d1.y - (xyx * d0.x + xyy * d0.y)};
      d2 += norm2(r);
    }
    out[i].d2min = d2;
  }
  return out;
}

void GrainMotion::nonaffine(const UnwrappedFrames& frames, std::size_t interval_frames) {
  Summary& s = m_summary;
  s.window = interval_frames * s.frame_interval;
  s.cutoff = m_o.cutoff;
  m_window_starts.clear();
  for (std::size_t a = 0; a + interval_frames < s.frames; a += interval_frames) m_window_starts.push_back(a);
  m_windows.assign(m_window_starts.size(), {});
  for (std::size_t a : m_window_starts) {
    const Box& box = frames.box(a);
    if (!(m_o.cutoff < 0.5 * std::min(box.length(), box.height())))
      throw InputError("--cutoff " + show(m_o.cutoff) + " is not below half the cell's smaller side (" +
                       show(0.5 * std::min(box.length(), box.height())) + " d)");
  }
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t w = 0; w < m_window_starts.size(); ++w)
    m_windows[w] = residuals(frames, m_window_starts[w], m_window_starts[w] + interval_frames);
  std::vector<double> all;
  for (const auto& window : m_windows)
    for (const Residual& r : window)
      if (std::isfinite(r.d2min)) all.push_back(r.d2min);
      else ++s.skipped;
  s.windows = m_windows.size();
  s.residuals = all.size();
  if (all.empty()) throw InputError("no grain has 3 neighbours within the D2min cutoff " + show(m_o.cutoff));
  s.d2min_mean = std::accumulate(all.begin(), all.end(), 0.0) / static_cast<double>(all.size());
  std::sort(all.begin(), all.end());
  s.d2min_median = all[all.size() / 2];
  s.d2min_p90 = all[std::min(all.size() - 1, all.size() * 9 / 10)];
  // log10 histogram, 10 bins a decade, over the decades the values span (zeros in the first).
  const double floor = std::max(all.front(), 1e-12), lo = std::floor(std::log10(floor)),
               hi = std::ceil(std::log10(std::max(all.back(), floor * 10)));
  const auto bins = static_cast<std::size_t>(std::min(10.0 * (hi - lo), 400.0));
  s.histogram_edges.resize(bins + 1);
  for (std::size_t k = 0; k <= bins; ++k) s.histogram_edges[k] = std::pow(10.0, lo + (hi - lo) * k / bins);
  s.histogram.assign(bins, 0.0);
  for (double v : all) {
    const double at = (std::log10(std::max(v, floor)) - lo) / (hi - lo) * bins;
    s.histogram[std::min(bins - 1, static_cast<std::size_t>(std::max(at, 0.0)))] += 1.0 / all.size();
  }
}

void GrainMotion::correlate(const UnwrappedFrames& frames) {
  Summary& s = m_summary;
  const std::size_t bins = static_cast<std::size_t>(std::ceil(m_o.reach / m_o.bin));
  // Up to correlation_windows windows spread over the run (each holds every pair of grains
  // within the reach: a few million), summed apart in parallel, then in window order.
  const std::size_t windows = m_windows.size(), used = std::min(windows, correlation_windows);
  std::vector<std::vector<double>> sums(used), counts(used);
  std::vector<double> variances(used, 0.0), samples(used, 0.0);
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t u = 0; u < used; ++u) {
    const std::size_t w = used > 1 ? u * (windows - 1) / (used - 1) : 0;
    std::vector<double>& sum = sums[u];
    std::vector<double>& count = counts[u];
    sum.assign(bins, 0.0);
    count.assign(bins, 0.0);
    const std::size_t a = m_window_starts[w];
    const Box& box = frames.box(a);
    const double reach = std::min(m_o.reach, 0.499 * std::min(box.length(), box.height()));
    const auto& r = m_windows[w];
    double mean = 0, n = 0;
    for (const Residual& v : r)
      if (std::isfinite(v.d2min)) mean += v.d2min, n += 1;
    mean /= n;
    const std::vector<Vec2> wrapped = frames.in_cell(a);
    std::vector<double> dev(r.size(), NAN);
    for (std::size_t k = 0; k < r.size(); ++k) {
      if (std::isfinite(r[k].d2min)) {
        dev[k] = r[k].d2min - mean;
        variances[u] += dev[k] * dev[k];
        samples[u] += 1;
      }
    }
    CellPairs grid(box, wrapped, reach);
    const auto& order = grid.order();
    const double reach2 = reach * reach;
    grid.for_each(box, [&](std::uint32_t p, std::uint32_t q) {
      const std::size_t i = order[p], j = order[q];
      if (!std::isfinite(dev[i]) || !std::isfinite(dev[j])) return;
      const double d2 = norm2(box.minimum_image(wrapped[j] - wrapped[i]));
      if (d2 >= reach2) return;
      const auto b = static_cast<std::size_t>(std::sqrt(d2) / m_o.bin);
      if (b >= bins) return;
      sum[b] += dev[i] * dev[j];
      count[b] += 1;
    });
  }
  std::vector<double> sum(bins, 0.0), count(bins, 0.0);
  double variance = 0, samples_all = 0;
  for (std::size_t u = 0; u < used; ++u) {
    for (std::size_t b = 0; b < bins; ++b) {
      sum[b] += sums[u][b];
      count[b] += counts[u][b];
    }
    variance += variances[u];
    samples_all += samples[u];
  }
  s.correlation_windows = used;
  variance /= samples_all;
  s.distances.clear();
  s.correlation.clear();
  // Bins with fewer than 1 % of the fullest bin's pairs (closer than grains touch) say little.
  const double fullest = *std::max_element(count.begin(), count.end());
  for (std::size_t b = 0; b < bins; ++b) {
    if (!(count[b] >= 0.01 * fullest) || count[b] == 0) continue;
    s.distances.push_back((b + 0.5) * m_o.bin);
    s.correlation.push_back(sum[b] / count[b] / variance);
  }
  // The decay from contact on (the first bins inside a grain hold no pairs).
  s.correlation_fit = fit_exponential(s.distances, s.correlation, 0.8, m_o.reach, 0.05, false, 0.5);
}

}  // namespace gs::analyze
