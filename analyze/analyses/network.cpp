#include "network.hpp"

#include "observables.hpp"

#include <algorithm>
#include <numbers>

#include "error.hpp"
#include "frame_observables.hpp"
#include "pair_search.hpp"

namespace gs::analyze {

namespace {

constexpr double pi = std::numbers::pi;

void add_outer(Tensor& t, double f, Vec2 a, Vec2 b) {  // t += f a ⊗ b
  t[0] += f * a.x * b.x;
  t[1] += f * a.x * b.y;
  t[2] += f * a.y * b.x;
  t[3] += f * a.y * b.y;
}

Tensor operator+(const Tensor& a, const Tensor& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3]}; }

Tensor scaled(const Tensor& a, double f) { return {a[0] * f, a[1] * f, a[2] * f, a[3] * f}; }

/// A(X) = 4 dev(X) / trace, the deviator of the symmetric part as a 2-vector.
Anisotropy deviator(const Tensor& x, double trace) {
  if (!(std::abs(trace) > 0)) return {NAN, NAN};
  return {2.0 * (x[0] - x[3]) / trace, 2.0 * (x[1] + x[2]) / trace};
}

void check_bins(const std::string& name, double width, double range) {
  if (!(width > 0) || !std::isfinite(width)) throw UsageError(name + " must be > 0 and finite; got " + show(width));
  if (!(range / width <= 1e6)) throw UsageError(name + " " + show(width) + " makes more than 10^6 bins");
}

}  // namespace

double Anisotropy::direction_deg() const {
  double theta = 0.5 * std::atan2(s, c) * 180.0 / pi;
  if (theta < 0) theta += 180.0;
  return theta;
}

NetworkAnalysis::NetworkAnalysis(double shear_rate, FrictionLimit limit, Options options)
    : m_shear_rate(shear_rate), m_limit(limit), m_options(options) {
  if (!std::isfinite(shear_rate)) throw UsageError("the shear rate must be finite; got " + show(shear_rate));
  if (options.angle_bins < 2 || options.angle_bins > 1000000)
    throw UsageError("--angle-bins must be in [2, 10^6]; got " + std::to_string(options.angle_bins));
  if (options.mobilisation_bins < 1 || options.mobilisation_bins > 1000000)
    throw UsageError("--mobilisation-bins must be in [1, 10^6]; got " + std::to_string(options.mobilisation_bins));
  check_bins("--force-bin", options.force_bin, 1.0);
  if (!(options.rdf_max >= 0) || !std::isfinite(options.rdf_max))
    throw UsageError("--rdf-max must be >= 0 and finite; got " + show(options.rdf_max));
  if (options.rdf_max > 0) check_bins("--rdf-bin", options.rdf_bin, options.rdf_max);
  if (options.rdf_every < 1 || options.rdf_every > 1000000000)
    throw UsageError("--rdf-every must be in [1, 10^9]; got " + std::to_string(options.rdf_every));
}

namespace {

/// What frames add up to: the totals behind every estimate of the summary.
struct Totals {
  Totals() = default;
  Tensor kinetic{}, contact{}, normal_compressive{}, normal_tensile{}, tangential_compressive{},
      tangential_tensile{}, strong{}, weak{};
  Tensor fabric{}, normal{}, tangential{}, branch{};
  double normal_force = 0.0, branch_length = 0.0;
  double grains = 0.0, contacts = 0.0, tensile = 0.0, strong_contacts = 0.0, rattlers = 0.0, between = 0.0;
  double sliding = 0.0, unfrictioned = 0.0, frames = 0.0;

  /// A frame's own totals.
  explicit Totals(const NetworkFrame& f)
      : kinetic(f.kinetic), contact(f.contact), normal_compressive(f.normal_compressive),
        normal_tensile(f.normal_tensile), tangential_compressive(f.tangential_compressive),
        tangential_tensile(f.tangential_tensile), strong(f.strong), weak(f.weak), fabric(f.fabric_sum),
        normal(f.normal_sum), tangential(f.tangential_sum), branch(f.branch_sum),
        normal_force(f.normal_force_sum), branch_length(f.branch_length_sum), grains(double(f.grains)),
        contacts(double(f.contacts)), tensile(double(f.tensile_contacts)),
        strong_contacts(double(f.strong_contacts)), rattlers(double(f.rattlers)),
        between(double(f.contacts_between)), sliding(double(f.sliding)), unfrictioned(double(f.unfrictioned)),
        frames(1.0) {}
  void add(const Totals& t, double sign) {
    auto each = [&](Tensor& a, const Tensor& b) {
      for (int c = 0; c < 4; ++c) a[c] += sign * b[c];
    };
    each(kinetic, t.kinetic); each(contact, t.contact);
    each(normal_compressive, t.normal_compressive); each(normal_tensile, t.normal_tensile);
    each(tangential_compressive, t.tangential_compressive); each(tangential_tensile, t.tangential_tensile);
    each(strong, t.strong); each(weak, t.weak);
    each(fabric, t.fabric); each(normal, t.normal); each(tangential, t.tangential); each(branch, t.branch);
    normal_force += sign * t.normal_force;
    branch_length += sign * t.branch_length;
    grains += sign * t.grains; contacts += sign * t.contacts; tensile += sign * t.tensile;
    strong_contacts += sign * t.strong_contacts; rattlers += sign * t.rattlers; between += sign * t.between;
    sliding += sign * t.sliding; unfrictioned += sign * t.unfrictioned;
    frames += sign * t.frames;
  }
  double pressure() const { return kinetic[3] + contact[3]; }
  double mu() const { return effective_friction(-(kinetic[1] + contact[1]), pressure()); }
  /// The anisotropies of the summed tensors: c, n, t, l.
  std::array<Anisotropy, 4> anisotropies() const {
    const Anisotropy c = deviator(fabric, contacts), n = deviator(normal, normal_force);
    const Anisotropy nt = deviator(normal + tangential, normal_force);
    return {c, n - c, nt - n, deviator(branch, branch_length) - c};
  }
  double mu_sff() const {
    double sc = 0.0, ss = 0.0;
    for (const Anisotropy& a : anisotropies()) {
      sc += a.c;
      ss += a.s;
    }
    return -0.5 * ss / (1.0 - 0.5 * sc);
  }
  double mu_sff_aligned() const {
    double sum = 0.0;
    for (const Anisotropy& a : anisotropies()) sum += a.magnitude();
    return 0.5 * sum;
  }
  double q_over_p() const {
    return std::hypot(0.5 * (contact[0] - contact[3]), 0.5 * (contact[1] + contact[2])) / (0.5 * (contact[0] + contact[3]));
  }
};

}  // namespace

namespace {

/// P(f_n/⟨f_n⟩) of a frame, over the range of its own bins (none when ⟨f_n⟩ ≤ 0: not
/// normalisable); out.mean_normal_force must be set.
void normal_force_histogram(const Frame& frame, double force_bin, NetworkFrame& out) {
  if (!(out.mean_normal_force > 0)) return;
  const ContactList& c = frame.contacts;
  const double scale = 1.0 / (out.mean_normal_force * force_bin);
  double low = INFINITY, high = -INFINITY;
  for (double fn : c.normal_force) {
    low = std::min(low, fn);
    high = std::max(high, fn);
  }
  out.force_first = static_cast<std::int64_t>(std::floor(low * scale));
  const auto last = static_cast<std::int64_t>(std::floor(high * scale));
  if (last - out.force_first >= 10000000)
    throw InputError("frame at step " + std::to_string(frame.step) + ": f_n/<f_n> spans " +
                     show((high - low) / out.mean_normal_force) + ", more than 10^7 bins of --force-bin " +
                     show(force_bin));
  out.force_histogram.assign(static_cast<std::size_t>(last - out.force_first + 1), 0.0);
  for (double fn : c.normal_force)
    out.force_histogram[static_cast<std::size_t>(static_cast<std::int64_t>(std::floor(fn * scale)) - out.force_first)] += 1.0;
}

/// One contact's friction mobilisation |f_t| / (μ f_limit) into the frame's counts (the limit known).
void count_mobilisation(const FrictionLimit& friction, double fn, double ft, double overlap, NetworkFrame& out) {
  const double limit = friction.friction * (friction.total ? std::max(fn, 0.0) : friction.stiffness * overlap);
  if (limit > 0) {
    const double mobilised = std::abs(ft) / limit;
    ++out.frictioned;
    out.sliding += mobilised >= 1.0 - 1e-9;
    const std::size_t mb = out.mobilisation_histogram.size();
    out.mobilisation_histogram[std::min(mb - 1, static_cast<std::size_t>(mobilised * double(mb)))] += 1.0;
  } else {
    ++out.unfrictioned;
  }
}

/// Rattlers (fewer than two contacts), the contacts between two others and the coordinations.
void count_rattlers(const Frame& frame, const std::vector<std::uint32_t>& degree, NetworkFrame& out) {
  const ContactList& c = frame.contacts;
  const std::size_t n = frame.size(), m = c.size();
  std::size_t between = 0;
  for (std::size_t e = 0; e < m; ++e) between += degree[c.i[e]] >= 2 && degree[c.j[e]] >= 2;
  for (std::size_t k = 0; k < n; ++k) out.rattlers += degree[k] < 2;
  out.contacts_between = between;
  out.coordination = 2.0 * double(m) / double(n);
  out.coordination_without_rattlers = n > out.rattlers ? 2.0 * double(between) / double(n - out.rattlers) : 0.0;
}

/// g(r)'s pair counts: pairs i < j closer than rdf_max, minimum image under the Lees–Edwards shift.
void count_pairs(const Frame& frame, const NetworkAnalysis::Options& options, NetworkFrame& out) {
  const Box& box = frame.box;
  const std::size_t n = frame.size();
  const double area = box.area();
  // g(r): pairs i < j closer than rdf_max, minimum image under the Lees–Edwards shift.
  const double reach = options.rdf_max;
  if (!(reach < 0.5 * std::min(box.length(), box.height())))
    throw InputError("frame at step " + std::to_string(frame.step) + ": g(r) up to " + show(reach) +
                     " d needs a cell of more than " + show(2 * reach) + " d each way, and it is " +
                     show(box.length()) + " x " + show(box.height()) + " (lower --rdf-max)");
  const auto rdf_bins = static_cast<std::size_t>(std::ceil(reach / options.rdf_bin - 1e-9));
  out.pair_counts.assign(rdf_bins, 0.0);
  const CellPairs cells(box, frame.position, reach);
  const std::vector<Vec2>& p = cells.positions();
  const double reach2 = reach * reach, inverse_bin = 1.0 / options.rdf_bin;
  cells.for_each(box, [&](std::uint32_t a, std::uint32_t b) {
    int row;  // both in the primary cell: the minimum image by comparisons
    const double r2 = norm2(box.minimum_image_in_cell(p[b] - p[a], row));
    if (r2 >= reach2) return;
    const auto bin = static_cast<std::size_t>(std::sqrt(r2) * inverse_bin);
    if (bin < rdf_bins) out.pair_counts[bin] += 1.0;
  });
  out.pair_norm = double(n) * double(n - 1) / area;
}

}  // namespace

NetworkFrame NetworkAnalysis::measure(const Frame& frame, bool pair_correlation) const {
  const Box& box = frame.box;
  const ContactList& c = frame.contacts;
  const std::size_t n = frame.size(), m = c.size();
  if (m == 0) throw InputError("frame at step " + std::to_string(frame.step) + " has no contacts");
  NetworkFrame out;
  out.strain = frame.strain;
  out.grains = n;
  out.contacts = m;
  const double area = box.area();
  out.kinetic = kinetic_stress_sum(frame, m_shear_rate);
  // Branch vectors, then the frame's means, then the parts that need them.
  std::vector<Vec2> branch(m);
  double sum_fn = 0.0, sum_abs = 0.0, sum_l = 0.0;
  for (std::size_t e = 0; e < m; ++e) {
    int row;  // both in the primary cell (Frame::validate): the minimum image by comparisons
    branch[e] = box.minimum_image_in_cell(frame.position[c.j[e]] - frame.position[c.i[e]], row);
    sum_fn += c.normal_force[e];
    sum_abs += std::abs(c.normal_force[e]);
    sum_l += norm(branch[e]);
  }
  out.mean_normal_force = sum_fn / double(m);
  out.mean_abs_normal_force = sum_abs / double(m);
  out.mean_branch = sum_l / double(m);
  Tensor fabric{}, chi_n{}, chi_t{}, chi_l{};
  const std::size_t bins = m_options.angle_bins;
  out.angle_count.assign(bins, 0.0);
  out.angle_normal.assign(bins, 0.0);
  out.angle_tangential.assign(bins, 0.0);
  out.angle_branch.assign(bins, 0.0);
  out.mobilisation_histogram.assign(m_limit.known() ? m_options.mobilisation_bins : 0, 0.0);
  std::vector<std::uint32_t> degree(n, 0);
  for (std::size_t e = 0; e < m; ++e) {
    const Vec2 r = branch[e];
    const double l = norm(r);
    const Vec2 u = r * (1.0 / l), t = perp(u);
    const double fn = c.normal_force[e], ft = c.tangential_force[e];
    const bool tensile = fn < 0;
    add_outer(tensile ? out.normal_tensile : out.normal_compressive, fn, u, r);
    add_outer(tensile ? out.tangential_tensile : out.tangential_compressive, ft, t, r);
    const bool strong = std::abs(fn) > out.mean_abs_normal_force;
    add_outer(strong ? out.strong : out.weak, fn, u, r);
    add_outer(strong ? out.strong : out.weak, ft, t, r);
    out.tensile_contacts += tensile;
    out.strong_contacts += strong;
    add_outer(fabric, 1.0, u, u);
    add_outer(chi_n, fn, u, u);
    add_outer(chi_l, l, u, u);
    // sym(t ⊗ n): its xx and yy parts are −n_x n_y and n_x n_y, its off-diagonal (n_x² − n_y²)/2.
    chi_t[0] -= ft * u.x * u.y;
    chi_t[3] += ft * u.x * u.y;
    chi_t[1] += 0.5 * ft * (u.x * u.x - u.y * u.y);
    chi_t[2] = chi_t[1];
    double theta = std::atan2(u.y, u.x);
    if (theta < 0) theta += pi;
    const auto b = std::min(bins - 1, static_cast<std::size_t>(theta / pi * double(bins)));
    out.angle_count[b] += 1.0;
    out.angle_normal[b] += fn;
    out.angle_tangential[b] += ft;
    out.angle_branch[b] += l;
    ++degree[c.i[e]];
    ++degree[c.j[e]];
    if (m_limit.known()) count_mobilisation(m_limit, fn, ft, c.overlap[e], out);
  }
  normal_force_histogram(frame, m_options.force_bin, out);
  out.contact = out.normal_compressive + out.normal_tensile + out.tangential_compressive + out.tangential_tensile;
  out.kinetic = scaled(out.kinetic, 1.0 / area);
  for (Tensor* t : {&out.contact, &out.normal_compressive, &out.normal_tensile, &out.tangential_compressive,
                    &out.tangential_tensile, &out.strong, &out.weak})
    *t = scaled(*t, 1.0 / area);
  out.fabric_sum = fabric;
  out.normal_sum = chi_n;
  out.tangential_sum = chi_t;
  out.branch_sum = chi_l;
  out.normal_force_sum = sum_fn;
  out.branch_length_sum = sum_l;
  count_rattlers(frame, degree, out);
  // The frame's anisotropies, μ* and the relation's estimates: those of its own totals, one
  // definition for a frame and for the summary.
  const Totals own(out);
  const auto anisotropies = own.anisotropies();
  out.fabric = anisotropies[0];
  out.normal = anisotropies[1];
  out.tangential = anisotropies[2];
  out.branch = anisotropies[3];
  out.pressure = own.pressure();
  out.mu = own.mu();
  out.mu_sff = own.mu_sff();
  out.mu_sff_aligned = own.mu_sff_aligned();
  out.q_over_p = own.q_over_p();
  if (m_options.rdf_max > 0 && pair_correlation) count_pairs(frame, m_options, out);
  return out;
}

void NetworkAnalysis::add(NetworkFrame frame) { m_frames.push_back(std::move(frame)); }


NetworkAnalysis::Summary NetworkAnalysis::summary() const {
  if (m_frames.empty()) throw InputError("no frame to analyse");
  Summary s;
  s.frames = m_frames.size();
  s.from_strain = m_frames.front().strain;
  s.to_strain = m_frames.back().strain;
  // Contiguous blocks of frames, their totals, and the whole.
  const std::size_t blocks = std::min<std::size_t>(16, m_frames.size());
  std::vector<Totals> block(blocks);
  Totals all;
  for (std::size_t k = 0; k < m_frames.size(); ++k) block[k * blocks / m_frames.size()].add(Totals(m_frames[k]), 1.0);
  for (const Totals& b : block) all.add(b, 1.0);
  // The estimate from the totals; the error by the jackknife over the blocks.
  auto estimate = [&](auto value) {
    Estimate e;
    e.samples = m_frames.size();
    e.mean = value(all);
    if (blocks < 2) return e;
    std::vector<double> left(blocks);
    double mean_left = 0.0;
    for (std::size_t b = 0; b < blocks; ++b) {
      Totals without = all;
      without.add(block[b], -1.0);
      left[b] = value(without);
      mean_left += left[b] / double(blocks);
    }
    double spread = 0.0;
    for (double v : left) spread += (v - mean_left) * (v - mean_left);
    e.error = std::sqrt(spread * double(blocks - 1) / double(blocks));
    return e;
  };
  s.pressure = estimate([](const Totals& t) { return t.pressure() / t.frames; });  // the mean σ_yy of a frame
  s.mu = estimate([](const Totals& t) { return t.mu(); });
  s.kinetic_share_p = estimate([](const Totals& t) { return t.kinetic[3] / t.pressure(); });
  s.kinetic_share_mu = estimate([](const Totals& t) { return -t.kinetic[1] / t.pressure(); });
  using Part = Tensor (*)(const Totals&);
  const std::vector<std::pair<std::string, Part>> parts = {
      {"contact", [](const Totals& t) { return t.contact; }},
      {"normal", [](const Totals& t) { return t.normal_compressive + t.normal_tensile; }},
      {"tangential", [](const Totals& t) { return t.tangential_compressive + t.tangential_tensile; }},
      {"compressive", [](const Totals& t) { return t.normal_compressive + t.tangential_compressive; }},
      {"tensile", [](const Totals& t) { return t.normal_tensile + t.tangential_tensile; }},
      {"normal_compressive", [](const Totals& t) { return t.normal_compressive; }},
      {"normal_tensile", [](const Totals& t) { return t.normal_tensile; }},
      {"tangential_compressive", [](const Totals& t) { return t.tangential_compressive; }},
      {"tangential_tensile", [](const Totals& t) { return t.tangential_tensile; }},
      {"strong", [](const Totals& t) { return t.strong; }},
      {"weak", [](const Totals& t) { return t.weak; }},
  };
  for (const auto& [name, part] : parts) {
    s.part_names.push_back(name);
    s.share_p.push_back(estimate([part = part](const Totals& t) { return part(t)[3] / t.pressure(); }));
    s.share_mu.push_back(estimate([part = part](const Totals& t) { return -part(t)[1] / t.pressure(); }));
  }
  s.a_c = estimate([](const Totals& t) { return t.anisotropies()[0].magnitude(); });
  s.a_n = estimate([](const Totals& t) { return t.anisotropies()[1].magnitude(); });
  s.a_t = estimate([](const Totals& t) { return t.anisotropies()[2].magnitude(); });
  s.a_l = estimate([](const Totals& t) { return t.anisotropies()[3].magnitude(); });
  const auto directions = all.anisotropies();
  s.theta_c = directions[0].direction_deg();
  s.theta_n = directions[1].direction_deg();
  s.theta_t = directions[2].direction_deg();
  s.theta_l = directions[3].direction_deg();
  s.mu_sff = estimate([](const Totals& t) { return t.mu_sff(); });
  s.mu_sff_aligned = estimate([](const Totals& t) { return t.mu_sff_aligned(); });
  s.q_over_p = estimate([](const Totals& t) { return t.q_over_p(); });
  s.sff_error = estimate([](const Totals& t) { return t.mu_sff() - t.mu(); });
  s.sff_aligned_error = estimate([](const Totals& t) { return t.mu_sff_aligned() - t.mu(); });
  s.tensile_fraction = estimate([](const Totals& t) { return t.tensile / t.contacts; });
  s.strong_fraction = estimate([](const Totals& t) { return t.strong_contacts / t.contacts; });
  s.rattler_fraction = estimate([](const Totals& t) { return t.rattlers / t.grains; });
  s.coordination = estimate([](const Totals& t) { return 2.0 * t.contacts / t.grains; });
  s.coordination_without_rattlers = estimate([](const Totals& t) { return 2.0 * t.between / (t.grains - t.rattlers); });
  if (m_limit.known()) {
    s.sliding_fraction = estimate([](const Totals& t) { return t.sliding / t.contacts; });
    s.unfrictioned_fraction = estimate([](const Totals& t) { return t.unfrictioned / t.contacts; });
  } else {
    s.sliding_fraction = s.unfrictioned_fraction = {NAN, NAN, 0};
  }
  distributions(s);
  return s;
}

void NetworkAnalysis::distributions(Summary& s) const {
  std::map<std::int64_t, double> forces;
  double force_total = 0.0;
  std::vector<double> mobilisation(m_limit.known() ? m_options.mobilisation_bins : 0, 0.0);
  double mobilisation_total = 0.0;
  const std::size_t bins = m_options.angle_bins;
  std::vector<double> count(bins, 0.0), normal(bins, 0.0), tangential(bins, 0.0), length(bins, 0.0);
  double mean_fn = 0.0, mean_l = 0.0, contacts = 0.0;
  std::vector<double> pairs, norm;
  for (const NetworkFrame& f : m_frames) {
    for (std::size_t k = 0; k < f.force_histogram.size(); ++k)
      if (f.force_histogram[k] > 0) {
        forces[f.force_first + static_cast<std::int64_t>(k)] += f.force_histogram[k];
        force_total += f.force_histogram[k];
      }
    for (std::size_t b = 0; b < mobilisation.size(); ++b) {
      mobilisation[b] += f.mobilisation_histogram[b];
      mobilisation_total += f.mobilisation_histogram[b];
    }
    for (std::size_t b = 0; b < bins; ++b) {
      count[b] += f.angle_count[b];
      normal[b] += f.angle_normal[b];
      tangential[b] += f.angle_tangential[b];
      length[b] += f.angle_branch[b];
    }
    mean_fn += f.mean_normal_force * double(f.contacts);
    mean_l += f.mean_branch * double(f.contacts);
    contacts += double(f.contacts);
    if (pairs.size() < f.pair_counts.size()) pairs.resize(f.pair_counts.size(), 0.0);
    for (std::size_t b = 0; b < f.pair_counts.size(); ++b) pairs[b] += f.pair_counts[b];
    norm.push_back(f.pair_norm);
  }
  mean_fn /= contacts;
  mean_l /= contacts;
  const double width = m_options.force_bin;
  for (const auto& [bin, value] : forces) {
    s.force_x.push_back((double(bin) + 0.5) * width);
    s.force_density.push_back(value / (force_total * width));
  }
  const double mb = double(mobilisation.size());
  for (std::size_t b = 0; b < mobilisation.size(); ++b) {
    s.mobilisation_x.push_back((double(b) + 0.5) / mb);
    s.mobilisation_density.push_back(mobilisation_total > 0 ? mobilisation[b] * mb / mobilisation_total : NAN);
  }
  const double dtheta = pi / double(bins);
  for (std::size_t b = 0; b < bins; ++b) {
    s.angle_deg.push_back((double(b) + 0.5) * 180.0 / double(bins));
    s.angle_density.push_back(count[b] / (contacts * dtheta));
    s.angle_normal.push_back(count[b] > 0 ? normal[b] / count[b] / mean_fn : NAN);
    s.angle_tangential.push_back(count[b] > 0 ? tangential[b] / count[b] / mean_fn : NAN);
    s.angle_branch.push_back(count[b] > 0 ? length[b] / count[b] / mean_l : NAN);
  }
  double norm_sum = 0.0;
  for (double x : norm) norm_sum += x;
  for (std::size_t b = 0; b < pairs.size(); ++b) {
    const double r0 = double(b) * m_options.rdf_bin, r1 = std::min(r0 + m_options.rdf_bin, m_options.rdf_max);
    s.rdf_r.push_back(0.5 * (r0 + r1));
    s.rdf_g.push_back(2.0 * pairs[b] / (norm_sum * pi * (r1 * r1 - r0 * r0)));
  }
}

}  // namespace gs::analyze
