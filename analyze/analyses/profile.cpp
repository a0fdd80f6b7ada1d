#include "profile.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "error.hpp"

namespace gs::analyze {

namespace {

/// Area of the disk of radius r centred at height 0 that lies below height t.
double disk_below(double r, double t) {
  if (t <= -r) return 0.0;
  if (t >= r) return std::numbers::pi * r * r;
  const double u = t / r;
  return r * r * (std::asin(u) + u * std::sqrt(1.0 - u * u)) + 0.5 * std::numbers::pi * r * r;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t k = v.size() / 2;
  return v.size() % 2 ? v[k] : 0.5 * (v[k - 1] + v[k]);
}

}  // namespace

void FlowProfile::Sums::reset(std::size_t bins) {
  for (auto* v : {&mass, &momentum, &area, &sxy, &syy}) v->assign(bins, 0.0);
  frames = 0;
}

FlowProfile::FlowProfile(double shear_rate, Options options) : m_rate(shear_rate), m_options(options) {
  if (!(shear_rate > 0) || !std::isfinite(shear_rate))
    throw UsageError("profiles need a shear rate > 0; got " + show(shear_rate));
  if (!(options.window > 0) || !std::isfinite(options.window))
    throw UsageError("profile window must be a strain > 0; got " + show(options.window));
  if (!(options.localised_above > 0) || !std::isfinite(options.localised_above))
    throw UsageError("localisation threshold must be > 0; got " + show(options.localised_above));
  if (!(options.fractured_below > 0 && options.fractured_below < 1))
    throw UsageError("fracture threshold must be a ratio in (0, 1); got " + show(options.fractured_below));
  if (options.bins > 1000000) throw UsageError("--bins must be at most 10^6 (0: automatic); got " + std::to_string(options.bins));
}

std::vector<double> FlowProfile::centres() const {
  std::vector<double> s(m_bins);
  for (std::size_t b = 0; b < m_bins; ++b) s[b] = (b + 0.5) / double(m_bins);
  return s;
}

void FlowProfile::add(const Frame& frame) {
  frame.validate();
  const Box& box = frame.box;
  const double length = box.length(), height = box.height();
  if (m_bins == 0) {
    m_bins = m_options.bins ? m_options.bins
                            : std::max<std::size_t>(4, static_cast<std::size_t>(height / 4.0));
    m_total.reset(m_bins);
    m_window.reset(m_bins);
  }
  if (m_window.frames && frame.strain - m_window.first >= m_options.window * (1 - 1e-9)) close_window();
  const std::size_t bins = m_bins;
  const double dy = height / double(bins);
  // A bin thinner than a grain counts grains, not a flow: its profile fluctuates from bin to bin
  // and the verdict would call a homogeneous flow banded.
  if (dy < 1.0)
    throw InputError("frame at step " + std::to_string(frame.step) + ": --bins " + std::to_string(bins) +
                     " makes bins of H/" + std::to_string(bins) + " = " + show(dy) +
                     " d, thinner than a grain (at least 1 d; the default is about 4 d)");
  const double scale = 1.0 / (m_rate * height);  // velocities in units of γ̇ H
  std::vector<double> mass(bins, 0.0), momentum(bins, 0.0), area(bins, 0.0), sxy(bins, 0.0), syy(bins, 0.0);
  auto bin_of = [&](double y) {
    const double s = y / height;
    return std::min(bins - 1, static_cast<std::size_t>(std::max(0.0, s) * double(bins)));
  };
  for (std::size_t k = 0; k < frame.size(); ++k) {
    const Vec2 r = frame.position[k], v = frame.velocity[k];
    const double m = frame.mass[k], radius = frame.radius[k];
    const std::size_t b = bin_of(r.y);
    mass[b] += m;
    momentum[b] += m * v.x * scale;
    const Vec2 dv{v.x - m_rate * (r.y - 0.5 * height), v.y};
    sxy[b] += m * dv.x * dv.y;
    syy[b] += m * dv.y * dv.y;
    // The disk's area in each strip; its images below y = 0 and above y = H fill the strips
    // at the other side.
    for (double shift : {-height, 0.0, height}) {
      const double y = r.y + shift;
      if (y + radius <= 0 || y - radius >= height) continue;
      const std::size_t lo = bin_of(std::max(0.0, y - radius)), hi = bin_of(std::min(height, y + radius));
      for (std::size_t c = lo; c <= hi; ++c)
        area[c] += disk_below(radius, c * dy + dy - y) - disk_below(radius, c * dy - y);
    }
  }
  const ContactList& contacts = frame.contacts;
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    const std::uint32_t i = contacts.i[c], j = contacts.j[c];
    const Vec2 dr = box.minimum_image(frame.position[j] - frame.position[i]);
    const double dist = norm(dr);
    if (!(dist > 0)) continue;
    const Vec2 n = (1.0 / dist) * dr;
    const Vec2 f = contacts.normal_force[c] * n + contacts.tangential_force[c] * perp(n);
    const double fxy = f.x * dr.y, fyy = f.y * dr.y;
    const double y0 = frame.position[i].y, y1 = y0 + dr.y;
    if (std::abs(dr.y) < 1e-12 * height) {
      sxy[bin_of(y0)] += fxy;
      syy[bin_of(y0)] += fyy;
      continue;
    }
    // Split the branch's height over the bins it crosses, in the periodic strip of bins.
    const double lo = std::min(y0, y1), hi = std::max(y0, y1), span = hi - lo;
    for (double y = lo; y < hi;) {
      double cell = std::floor(y / dy);
      if (!((cell + 1) * dy > y)) cell += 1;  // y on a bin edge, rounded down
      const double top = std::min(hi, (cell + 1) * dy);
      long index = static_cast<long>(cell) % static_cast<long>(bins);
      if (index < 0) index += static_cast<long>(bins);
      const double part = (top - y) / span;
      sxy[index] += part * fxy;
      syy[index] += part * fyy;
      y = top;
    }
  }
  const double strip = length * dy;
  for (Sums* s : {&m_total, &m_window}) {
    if (s->frames == 0) s->first = frame.strain;
    s->last = frame.strain;
    ++s->frames;
    for (std::size_t b = 0; b < bins; ++b) {
      s->mass[b] += mass[b];
      s->momentum[b] += momentum[b];
      s->area[b] += area[b] / strip;
      s->sxy[b] += sxy[b] / strip;
      s->syy[b] += syy[b] / strip;
    }
  }
  ++m_frames;
}

void FlowProfile::profiles(const Sums& s, std::vector<double>& u, std::vector<double>& nu,
                           std::vector<double>& g) {
  const std::size_t bins = s.mass.size();
  u.assign(bins, NAN);
  nu.assign(bins, 0.0);
  g.assign(bins, NAN);
  for (std::size_t b = 0; b < bins; ++b) {
    if (s.mass[b] > 0) u[b] = s.momentum[b] / s.mass[b];
    nu[b] = s.area[b] / double(s.frames);
  }
  const double ds = 1.0 / double(bins);
  for (std::size_t b = 0; b < bins; ++b) {
    // Neighbours across the cell's edges are the images, shifted by ∓1 in units of γ̇ H.
    const double above = b + 1 < bins ? u[b + 1] : u[0] + 1.0;
    const double below = b > 0 ? u[b - 1] : u[bins - 1] - 1.0;
    g[b] = (above - below) / (2.0 * ds);
  }
}

void FlowProfile::close_window() {
  if (m_window.frames == 0) return;
  std::vector<double> u, nu, g;
  profiles(m_window, u, nu, g);
  Window w;
  w.from_strain = m_window.first;
  w.to_strain = m_window.last;
  double squares = 0.0, sum_nu = 0.0;
  std::size_t counted = 0;
  for (std::size_t b = 0; b < g.size(); ++b) {
    sum_nu += nu[b];
    if (std::isfinite(g[b])) {
      squares += (g[b] - 1.0) * (g[b] - 1.0);
      ++counted;
    }
  }
  // An empty bin (no grain centre in a whole window) is a gap: as banded as it gets.
  w.localisation = counted == g.size() ? std::sqrt(squares / double(counted)) : INFINITY;
  const double mean_nu = sum_nu / double(nu.size());
  w.loosest_bin = static_cast<std::size_t>(std::min_element(nu.begin(), nu.end()) - nu.begin());
  w.loosest_ratio = mean_nu > 0 ? nu[w.loosest_bin] / mean_nu : 0.0;
  m_windows.push_back(w);
  m_window.reset(m_bins);
}

void FlowProfile::finish() {
  if (m_frames == 0) throw InputError("no frame to profile");
  close_window();
  profiles(m_total, m_u, m_nu, m_g);
  m_sxy.resize(m_bins);
  m_syy.resize(m_bins);
  for (std::size_t b = 0; b < m_bins; ++b) {
    m_sxy[b] = m_total.sxy[b] / double(m_total.frames);
    m_syy[b] = m_total.syy[b] / double(m_total.frames);
  }
  std::vector<double> lambda, loosest;
  double banded = 0, fractured = 0;
  for (const auto& w : m_windows) {
    lambda.push_back(w.localisation);
    loosest.push_back(w.loosest_ratio);
    banded += w.localisation > m_options.localised_above;
    fractured += w.loosest_ratio < m_options.fractured_below;
  }
  m_banded = banded / double(m_windows.size());
  m_fractured = fractured / double(m_windows.size());
  m_localisation = median(lambda);
  m_loosest = median(loosest);
  m_state = m_fractured >= 0.5 ? "fractured" : m_banded >= 0.5 ? "localised" : "homogeneous";
  m_verdict = m_state + ": localisation index " + brief(m_localisation) + " (banded above " +
              brief(m_options.localised_above) + " in " + brief(100 * m_banded) +
              " % of the windows), loosest layer at " + brief(m_loosest) + " of the mean nu (" +
              "fractured below " + brief(m_options.fractured_below) + " in " +
              brief(100 * m_fractured) + " % of the windows)";
}

FlowProfile::Summary FlowProfile::summary() const {
  Summary s;
  s.frames = m_frames;
  s.bins = m_bins;
  s.s = centres();
  s.v_x = m_u;
  s.solid_fraction = m_nu;
  s.sigma_xy = m_sxy;
  s.sigma_yy = m_syy;
  s.local_shear_rate = m_g;
  for (const Window& w : m_windows) {
    s.window_from.push_back(w.from_strain);
    s.window_to.push_back(w.to_strain);
    s.window_localisation.push_back(w.localisation);
    s.window_loosest_ratio.push_back(w.loosest_ratio);
  }
  s.localisation = m_localisation;
  s.loosest_ratio = m_loosest;
  s.banded_fraction = m_banded;
  s.fractured_fraction = m_fractured;
  s.state = m_state;
  s.verdict = m_verdict;
  return s;
}

}  // namespace gs::analyze
