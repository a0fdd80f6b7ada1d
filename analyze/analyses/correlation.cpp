#include "correlation.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <new>
#include <numbers>

#include "error.hpp"
#include "pair_search.hpp"

namespace gs::analyze {

/// FFTW buffers and plans, owned once and reused across frames.
struct SolidFractionCorrelation::Plans {
  double* real = nullptr;
  fftw_complex* spectrum = nullptr;
  fftw_plan forward = nullptr, backward = nullptr;
  Plans(std::size_t nx, std::size_t ny) {
    real = fftw_alloc_real(nx * ny);
    spectrum = fftw_alloc_complex(ny * (nx / 2 + 1));
    if (!real || !spectrum) throw InputError("cannot allocate FFT buffers");
    // Row-major [ny][nx]: x varies fastest.
    forward = fftw_plan_dft_r2c_2d(int(ny), int(nx), real, spectrum, FFTW_ESTIMATE);
    backward = fftw_plan_dft_c2r_2d(int(ny), int(nx), spectrum, real, FFTW_ESTIMATE);
  }
  ~Plans() {
    if (forward) fftw_destroy_plan(forward);
    if (backward) fftw_destroy_plan(backward);
    fftw_free(real);
    fftw_free(spectrum);
  }
  Plans(const Plans&) = delete;
  Plans& operator=(const Plans&) = delete;
};

/// The arrays of one transform: fftw_alloc gives the alignment the plans were made with.
struct Buffers {
  double* real;
  fftw_complex* spectrum;
  Buffers(std::size_t nx, std::size_t ny)
      : real(fftw_alloc_real(nx * ny)), spectrum(fftw_alloc_complex(ny * (nx / 2 + 1))) {
    if (!real || !spectrum) {
      fftw_free(real);
      fftw_free(spectrum);
      throw std::bad_alloc();
    }
  }
  ~Buffers() {
    fftw_free(real);
    fftw_free(spectrum);
  }
  Buffers(const Buffers&) = delete;
  Buffers& operator=(const Buffers&) = delete;
};

SolidFractionCorrelation::SolidFractionCorrelation(double spacing, double max_radius, Method method)
    : m_spacing(spacing), m_max_radius(max_radius), m_method(method) {
  if (!(spacing > 0)) throw UsageError("--spacing must be > 0; got " + show(spacing));
  if (!(max_radius > spacing)) throw UsageError("--max-radius must exceed the spacing; got " + show(max_radius));
  if (!(max_radius / spacing <= 1e6))
    throw UsageError("--max-radius " + show(max_radius) + " over --spacing " + show(spacing) + " makes more than 10^6 bins");
  const auto bins = static_cast<std::size_t>(std::ceil(max_radius / spacing)) + 1;
  for (auto* v : {&m_sum, &m_count, &m_sum_x, &m_count_x, &m_sum_y, &m_count_y}) v->assign(bins, 0.0);
}

SolidFractionCorrelation::~SolidFractionCorrelation() = default;

SolidFractionCorrelation::Terms SolidFractionCorrelation::terms(const Frame& frame,
                                                               const std::function<double(Vec2)>& field) {
  const Box& box = frame.box;
  if (!m_plans) {
    // Bounded before anything is allocated: 2^26 cells (half a GiB a field) is far beyond what
    // d/32, the finest spacing that still changes L_c (docs/accuracy.md), asks of 10^6 grains.
    const double wanted = (box.length() / m_spacing) * (box.height() / m_spacing);
    if (!(wanted <= double(1 << 26)))
      throw InputError("frame at step " + std::to_string(frame.step) + ": --spacing " + show(m_spacing) +
                       " makes a grid of " + show(wanted) + " cells over the cell " + show(box.length()) +
                       " x " + show(box.height()) + ", more than 2^26");
    m_nx = std::max<std::size_t>(8, static_cast<std::size_t>(std::lround(box.length() / m_spacing)));
    m_ny = std::max<std::size_t>(8, static_cast<std::size_t>(std::lround(box.height() / m_spacing)));
    m_plans = std::make_unique<Plans>(m_nx, m_ny);
  }
  const std::size_t nx = m_nx, ny = m_ny, cells = nx * ny;
  std::vector<double> values(cells);
  double mean = 0.0;
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      Vec2 r = box.from_fractional({(double(i) + 0.5) / double(nx), (double(j) + 0.5) / double(ny)});
      box.wrap(r);
      const double v = field(r);
      if (!std::isfinite(v)) throw InputError("frame at step " + std::to_string(frame.step) + ": non-finite field value");
      values[j * nx + i] = v;
      mean += v;
    }
  mean /= double(cells);
  for (double& v : values) v -= mean;
  const std::size_t bins = m_sum.size();
  std::vector<double> sum(bins, 0.0), count(bins, 0.0), sx(bins, 0.0), cx(bins, 0.0), sy(bins, 0.0),
      cy(bins, 0.0);
  auto accumulate = [&](Vec2 lag, double c) {
    const Vec2 R = box.minimum_image(lag);
    const double radius = norm(R);
    const auto b = static_cast<std::size_t>(std::lround(radius / m_spacing));
    if (b >= bins) return;
    sum[b] += c;
    count[b] += 1.0;
    const double angle = std::atan2(std::abs(R.y), std::abs(R.x));
    if (angle < std::numbers::pi / 8) { sx[b] += c; cx[b] += 1.0; }
    if (angle > 3 * std::numbers::pi / 8) { sy[b] += c; cy[b] += 1.0; }
  };
  double variance = 0.0;
  for (double v : values) variance += v * v;
  variance /= double(cells);
  if (!(variance > 0)) throw InputError("frame at step " + std::to_string(frame.step) + ": the field is uniform; F(R) is undefined");
  if (m_method == Method::fft) {
    // The plans with this frame's own buffers (fftw_execute_dft_*: safe on several threads).
    Buffers buffers(nx, ny);
    std::copy(values.begin(), values.end(), buffers.real);
    fftw_execute_dft_r2c(m_plans->forward, buffers.real, buffers.spectrum);
    const std::size_t half = nx / 2 + 1;
    for (std::size_t k = 0; k < ny * half; ++k) {
      const double re = buffers.spectrum[k][0], im = buffers.spectrum[k][1];
      buffers.spectrum[k][0] = re * re + im * im;
      buffers.spectrum[k][1] = 0.0;
    }
    fftw_execute_dft_c2r(m_plans->backward, buffers.spectrum, buffers.real);
    // c2r is unnormalised: divide by cells for the inverse and by cells for the mean.
    const double norm_factor = 1.0 / (double(cells) * double(cells) * variance);
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const Vec2 lag = box.from_fractional({double(i) / double(nx), double(j) / double(ny)});
        accumulate(lag, buffers.real[j * nx + i] * norm_factor);
      }
  } else {
    // Real space: each lag's product averaged over every grid point, for the lags with
    // |R| ≤ max_radius (the grid's lags, so it must agree with the FFT to round-off).
    const auto rx = static_cast<long>(std::ceil((m_max_radius + std::abs(box.offset())) / box.length() * double(nx))) + 1;
    const auto ry = static_cast<long>(std::ceil(m_max_radius / box.height() * double(ny))) + 1;
    for (long dj = -ry; dj <= ry; ++dj)
      for (long di = -rx; di <= rx; ++di) {
        const Vec2 lag = box.from_fractional({double(di) / double(nx), double(dj) / double(ny)});
        if (norm(lag) > m_max_radius + m_spacing) continue;
        const std::size_t si = static_cast<std::size_t>(((di % long(nx)) + long(nx)) % long(nx));
        const std::size_t sj = static_cast<std::size_t>(((dj % long(ny)) + long(ny)) % long(ny));
        double c = 0.0;
        for (std::size_t j = 0; j < ny; ++j) {
          const std::size_t j2 = (j + sj) % ny;
          for (std::size_t i = 0; i < nx; ++i) c += values[j * nx + i] * values[j2 * nx + (i + si) % nx];
        }
        accumulate(lag, c / (double(cells) * variance));
      }
  }
  return {std::move(sum), std::move(count), std::move(sx), std::move(cx), std::move(sy), std::move(cy)};
}

void SolidFractionCorrelation::add(const Terms& t) {
  for (std::size_t b = 0; b < m_sum.size(); ++b) {
    if (t.count[b] > 0) { m_sum[b] += t.sum[b] / t.count[b]; m_count[b] += 1.0; }
    if (t.count_x[b] > 0) { m_sum_x[b] += t.sum_x[b] / t.count_x[b]; m_count_x[b] += 1.0; }
    if (t.count_y[b] > 0) { m_sum_y[b] += t.sum_y[b] / t.count_y[b]; m_count_y[b] += 1.0; }
  }
  ++m_frames;
}

std::vector<double> SolidFractionCorrelation::radii() const {
  std::vector<double> r;
  for (std::size_t b = 0; b < m_sum.size(); ++b)
    if (m_count[b] > 0) r.push_back(double(b) * m_spacing);
  return r;
}

std::vector<double> SolidFractionCorrelation::values() const {
  std::vector<double> v;
  for (std::size_t b = 0; b < m_sum.size(); ++b)
    if (m_count[b] > 0) v.push_back(m_sum[b] / m_count[b]);
  return v;
}

double SolidFractionCorrelation::anisotropy() const {
  double total = 0.0;
  std::size_t n = 0;
  for (std::size_t b = 1; b < m_sum.size() && double(b) * m_spacing <= 3.0; ++b)
    if (m_count_x[b] > 0 && m_count_y[b] > 0) {
      total += std::abs(m_sum_x[b] / m_count_x[b] - m_sum_y[b] / m_count_y[b]);
      ++n;
    }
  return n ? total / double(n) : 0.0;
}

ExponentialFit SolidFractionCorrelation::fit(double fit_min, double floor) const {
  return fit_exponential(radii(), values(), fit_min, m_max_radius, floor, false);
}

GrainCorrelation::GrainCorrelation(double bin, double max_radius) : m_bin(bin), m_max_radius(max_radius) {
  if (!(bin > 0)) throw UsageError("--spacing (the distance bin) must be > 0; got " + show(bin));
  if (!(max_radius > bin)) throw UsageError("--max-radius must exceed the bin; got " + show(max_radius));
  if (!(max_radius / bin <= 1e6))
    throw UsageError("--max-radius " + show(max_radius) + " over the bin " + show(bin) + " makes more than 10^6 bins");
  const auto bins = static_cast<std::size_t>(std::ceil(max_radius / bin));
  m_sum.assign(bins, 0.0);
  m_count.assign(bins, 0.0);
}

GrainCorrelation::Terms GrainCorrelation::terms(const Frame& frame, const std::vector<double>& nu) const {
  const std::size_t n = frame.size();
  if (nu.size() != n)
    throw InputError("frame at step " + std::to_string(frame.step) + ": " + std::to_string(nu.size()) +
                     " local solid fractions for " + std::to_string(n) + " grains");
  const std::size_t bins = m_sum.size();
  Terms t{std::vector<double>(bins, 0.0), std::vector<double>(bins, 0.0)};
  double mean = 0.0;
  for (double v : nu) mean += v;
  mean /= double(n);
  std::vector<double> delta(n);
  double variance = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    delta[k] = nu[k] - mean;
    variance += delta[k] * delta[k];
  }
  variance /= double(n);
  if (!(variance > 0)) return t;  // a uniform field has no fluctuation to correlate
  t.used = true;
  const Box& box = frame.box;
  const double reach = std::min(m_max_radius, 0.5 * std::min(box.length(), box.height()));
  const double reach2 = reach * reach, inverse_bin = 1.0 / m_bin;
  auto pair = [&](Vec2 ri, double di, Vec2 rj, double dj) {
    const double r2 = norm2(box.minimum_image(rj - ri));
    if (r2 >= reach2) return;
    const auto b = static_cast<std::size_t>(std::sqrt(r2) * inverse_bin);
    if (b >= bins) return;
    t.sum[b] += di * dj;
    t.count[b] += 1.0;
  };
  // The fluctuations copied in the search's order, beside its positions (pair_search.hpp).
  const CellPairs cells(box, frame.position, reach);
  std::vector<double> fluctuation(n);
  for (std::size_t slot = 0; slot < n; ++slot) fluctuation[slot] = delta[cells.order()[slot]];
  const std::vector<Vec2>& position = cells.positions();
  cells.for_each(box, [&](std::uint32_t a, std::uint32_t b) {
    pair(position[a], fluctuation[a], position[b], fluctuation[b]);
  });
  for (std::size_t b = 0; b < bins; ++b)
    if (t.count[b] > 0) t.sum[b] /= t.count[b] * variance;
  return t;
}

void GrainCorrelation::add(const Terms& t) {
  if (!t.used) return;
  for (std::size_t b = 0; b < m_sum.size(); ++b)
    if (t.count[b] > 0) {
      m_sum[b] += t.sum[b];
      m_count[b] += 1.0;
    }
  ++m_frames;
}

std::vector<double> GrainCorrelation::radii() const {
  std::vector<double> r{0.0};
  for (std::size_t b = 0; b < m_sum.size(); ++b)
    if (m_count[b] > 0) r.push_back((double(b) + 0.5) * m_bin);
  return r;
}

std::vector<double> GrainCorrelation::values() const {
  std::vector<double> v{1.0};
  for (std::size_t b = 0; b < m_sum.size(); ++b)
    if (m_count[b] > 0) v.push_back(m_sum[b] / m_count[b]);
  return v;
}

ExponentialFit GrainCorrelation::fit(double fit_min, double floor) const {
  return fit_exponential(radii(), values(), fit_min, m_max_radius, floor, false);
}

LocalSolidFractionCorrelation::Method LocalSolidFractionCorrelation::parse_method(const std::string& name) {
  if (name == "fft") return Method::fft;
  if (name == "direct") return Method::direct;
  if (name == "grains") return Method::grains;
  throw UsageError("--method must be fft, direct or grains; got '" + name + "'");
}

const char* LocalSolidFractionCorrelation::method_name(Method method) {
  return method == Method::fft ? "fft" : method == Method::direct ? "direct" : "grains";
}

LocalSolidFractionCorrelation::LocalSolidFractionCorrelation(Method method, double spacing, double max_radius)
    : m_method(method), m_spacing(spacing) {
  if (method == Method::grains)
    m_pairs.emplace(spacing, max_radius);
  else
    m_field.emplace(spacing, max_radius,
                    method == Method::fft ? SolidFractionCorrelation::Method::fft : SolidFractionCorrelation::Method::direct);
}

LocalSolidFractionCorrelation::Terms LocalSolidFractionCorrelation::terms(
    const Frame& frame, const std::function<const RadicalTessellation&()>& tessellate) {
  Terms t;
  if (m_pairs && !frame.local_solid_fraction.empty()) {
    t.grains = m_pairs->terms(frame, frame.local_solid_fraction);
    return t;
  }
  const RadicalTessellation& tessellation = tessellate();
  const std::vector<double>& nu =
      frame.local_solid_fraction.empty() ? tessellation.solid_fractions() : frame.local_solid_fraction;
  if (m_pairs)
    t.grains = m_pairs->terms(frame, nu);
  else
    t.grid = m_field->terms(frame, [&](Vec2 r) { return nu[tessellation.locate(r)]; });
  return t;
}

void LocalSolidFractionCorrelation::add(const Terms& t, double strain) {
  if (t.grains) m_pairs->add(*t.grains);
  if (t.grid) m_field->add(*t.grid);
  if (std::isnan(m_first_strain)) m_first_strain = strain;
  m_last_strain = strain;
}

std::size_t LocalSolidFractionCorrelation::frames() const { return m_pairs ? m_pairs->frames() : m_field->frames(); }

LocalSolidFractionCorrelation::Summary LocalSolidFractionCorrelation::summary(double fit_min) const {
  Summary s;
  s.method = m_method;
  s.frames = frames();
  if (s.frames == 0) throw InputError("no frame to correlate");
  s.spacing = m_spacing;
  s.from_strain = m_first_strain;
  s.to_strain = m_last_strain;
  const double fit_from = fit_min >= 0 ? fit_min : (m_pairs ? 1.0 : m_spacing);
  s.fit = m_pairs ? m_pairs->fit(fit_from) : m_field->fit(fit_from);
  s.radii = m_pairs ? m_pairs->radii() : m_field->radii();
  s.values = m_pairs ? m_pairs->values() : m_field->values();
  s.anisotropy = m_pairs ? NAN : m_field->anisotropy();
  return s;
}

}  // namespace gs::analyze
