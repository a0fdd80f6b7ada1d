#include "fields.hpp"

#include <algorithm>
#include <numbers>

#include "error.hpp"

namespace gs::analyze {

Kernel parse_kernel(const std::string& name) {
  if (name == "gaussian") return Kernel::gaussian;
  if (name == "lucy") return Kernel::lucy;
  throw UsageError("--kernel: '" + name + "' is not gaussian or lucy");
}

const char* kernel_name(Kernel k) { return k == Kernel::gaussian ? "gaussian" : "lucy"; }

void CoarseGrainedFields::Sums::reset(std::size_t nodes) {
  for (auto* v : {&nu, &rho, &px, &py}) v->assign(nodes, 0.0);
  for (int c = 0; c < 4; ++c) {
    kinetic[c].assign(nodes, 0.0);
    contact[c].assign(nodes, 0.0);
  }
}

void CoarseGrainedFields::Sums::add(const Sums& o) {
  const auto plus = [](std::vector<double>& a, const std::vector<double>& b) {
    for (std::size_t k = 0; k < a.size(); ++k) a[k] += b[k];
  };
  plus(nu, o.nu);
  plus(rho, o.rho);
  plus(px, o.px);
  plus(py, o.py);
  for (int c = 0; c < 4; ++c) {
    plus(kinetic[c], o.kinetic[c]);
    plus(contact[c], o.contact[c]);
  }
}

CoarseGrainedFields::CoarseGrainedFields(double shear_rate, Options o) : m_rate(shear_rate), m_o(o) {
  if (!(shear_rate > 0) || !std::isfinite(shear_rate))
    throw UsageError("fields need a positive shear rate; got " + show(shear_rate));
  if (!(o.width > 0) || !std::isfinite(o.width)) throw UsageError("--width must be a positive number; got " + show(o.width));
  if (o.spacing == 0) m_o.spacing = 0.5 * o.width;
  if (!(m_o.spacing > 0) || !std::isfinite(m_o.spacing))
    throw UsageError("--spacing must be a positive number (0: width/2); got " + show(o.spacing));
  m_too_coarse = m_o.spacing > 0.5 * o.width * (1 + 1e-9);
}

namespace {

/// The nodes a point reaches and its normalised kernel weights (Σ weight ΔA = 1).
struct Reach {
  std::vector<std::size_t> node;
  std::vector<double> weight;
  /// The row of the image (−1, 0, +1) through which each node was reached: an image across the
  /// sheared top or bottom moves with v ± (dδ/dt, 0), the Lees–Edwards velocity of its row.
  std::vector<int> row;
};

class Grid {
 public:
  Grid(const Box& box, std::size_t nx, std::size_t ny, Kernel kernel, double width)
      : m_box(box), m_nx(nx), m_ny(ny), m_dx(box.length() / nx), m_dy(box.height() / ny), m_kernel(kernel),
        m_width(width), m_reach(kernel == Kernel::gaussian ? 3 * width : width) {}
  double node_area() const { return m_dx * m_dy; }
  double reach() const { return m_reach; }

  /// Fills `out` for point p (in the primary cell, or near it: a branch's far end); false
  /// when no node lies within the reach.
  bool reach_from(Vec2 p, Reach& out) const {
    out.node.clear();
    out.weight.clear();
    out.row.clear();
    double sum = 0;
    const double r2 = m_reach * m_reach;
    // Each node is reached through one image of p at most (the reach is below half a side).
    // The Gaussian factorises, exp(−dx²/2w²) exp(−dy²/2w²): one exponential per column and
    // per row of nodes instead of one per node.
    const bool gaussian = m_kernel == Kernel::gaussian;
    m_box.for_each_image(1, 1, [&](ImageShift t) {
      const Vec2 q = m_box.image(p, t);
      const long b0 = std::max(0L, static_cast<long>(std::ceil((q.y - m_reach) / m_dy - 0.5)));
      const long b1 = std::min(static_cast<long>(m_ny) - 1, static_cast<long>(std::floor((q.y + m_reach) / m_dy - 0.5)));
      const long a0 = std::max(0L, static_cast<long>(std::ceil((q.x - m_reach) / m_dx - 0.5)));
      const long a1 = std::min(static_cast<long>(m_nx) - 1, static_cast<long>(std::floor((q.x + m_reach) / m_dx - 0.5)));
      if (b0 > b1 || a0 > a1) return;
      if (gaussian) {
        m_column.resize(static_cast<std::size_t>(a1 - a0 + 1));
        for (long a = a0; a <= a1; ++a) {
          const double dx = (a + 0.5) * m_dx - q.x;
          m_column[static_cast<std::size_t>(a - a0)] = std::exp(-0.5 * dx * dx / (m_width * m_width));
        }
      }
      for (long b = b0; b <= b1; ++b) {
        const double dy = (b + 0.5) * m_dy - q.y;
        const double row_factor = gaussian ? std::exp(-0.5 * dy * dy / (m_width * m_width)) : 0.0;
        for (long a = a0; a <= a1; ++a) {
          const double dx = (a + 0.5) * m_dx - q.x, d2 = dx * dx + dy * dy;
          if (d2 > r2) continue;
          const double w = gaussian ? m_column[static_cast<std::size_t>(a - a0)] * row_factor : lucy(std::sqrt(d2));
          if (!(w > 0)) continue;
          out.node.push_back(static_cast<std::size_t>(b) * m_nx + static_cast<std::size_t>(a));
          out.weight.push_back(w);
          out.row.push_back(t.row);
          sum += w;
        }
      }
    });
    if (!(sum > 0)) return false;
    const double scale = 1.0 / (sum * node_area());
    for (double& w : out.weight) w *= scale;
    return true;
  }

 private:
  double lucy(double r) const {
    const double s = r / m_width;
    return s >= 1 ? 0.0 : (1 + 3 * s) * (1 - s) * (1 - s) * (1 - s);
  }
  const Box& m_box;
  std::size_t m_nx, m_ny;
  double m_dx, m_dy;
  Kernel m_kernel;
  double m_width, m_reach;
  mutable std::vector<double> m_column;  ///< a factor per node column: one Grid per thread
};

/// The contact part of σ of contact e, f ⊗ r_ij (rows xx, xy, yx, yy; f the force on j from i),
/// and its branch r_ij (minimum image); false for coincident centres.
bool contact_tensor(const Frame& frame, std::size_t e, Vec2& branch, double (&t)[4]) {
  const ContactList& c = frame.contacts;
  branch = frame.box.minimum_image(frame.position[c.j[e]] - frame.position[c.i[e]]);
  const double length = norm(branch);
  if (!(length > 0)) return false;
  const Vec2 n = (1.0 / length) * branch;
  const Vec2 f = c.normal_force[e] * n + c.tangential_force[e] * perp(n);
  t[0] = f.x * branch.x, t[1] = f.x * branch.y, t[2] = f.y * branch.x, t[3] = f.y * branch.y;
  return true;
}

/// m δv ⊗ δv of grain k, δv about the imposed flow γ̇ (y − H/2).
void kinetic_tensor(const Frame& frame, std::size_t k, double rate, double (&t)[4]) {
  const Vec2 p = frame.position[k], v = frame.velocity[k];
  const double m = frame.mass[k];
  const Vec2 dv{v.x - rate * (p.y - 0.5 * frame.box.height()), v.y};
  t[0] = m * dv.x * dv.x, t[1] = m * dv.x * dv.y, t[2] = m * dv.y * dv.x, t[3] = m * dv.y * dv.y;
}

/// Chunks of a frame's grains and contacts summed apart and then in order: the maps are the
/// same bits for any number of threads.
constexpr std::size_t chunks = 8;

}  // namespace

double CoarseGrainedFields::integral_error(const Frame& frame, const Sums& sums, double dA) const {
  // The maps integrate to the cell's totals: their largest relative difference.
  const std::size_t n = frame.size(), c = frame.contacts.size();
  const auto integral = [&](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return s * dA;
  };
  double area = 0, mass = 0, kin[4] = {0, 0, 0, 0}, con[4] = {0, 0, 0, 0};
  double t[4];
  for (std::size_t k = 0; k < n; ++k) {
    area += std::numbers::pi * frame.radius[k] * frame.radius[k];
    mass += frame.mass[k];
    kinetic_tensor(frame, k, m_rate, t);
    for (int q = 0; q < 4; ++q) kin[q] += t[q];
  }
  Vec2 branch;
  for (std::size_t e = 0; e < c; ++e)
    if (contact_tensor(frame, e, branch, t))
      for (int q = 0; q < 4; ++q) con[q] += t[q];
  const auto off = [](double got, double want, double scale) { return std::abs(got - want) / scale; };
  double kin_scale = 1e-300, con_scale = 1e-300;
  for (int q = 0; q < 4; ++q) {
    kin_scale = std::max(kin_scale, std::abs(kin[q]));
    con_scale = std::max(con_scale, std::abs(con[q]));
  }
  double error = std::max(off(integral(sums.nu), area, area), off(integral(sums.rho), mass, mass));
  for (int q = 0; q < 4; ++q)
    error = std::max({error, off(integral(sums.kinetic[q]), kin[q], kin_scale),
                      off(integral(sums.contact[q]), con[q], con_scale)});
  return error;
}

void CoarseGrainedFields::add(const Frame& frame) {
  const std::string where = "frame at step " + std::to_string(frame.step);
  const Box& box = frame.box;
  Maps& m = m_maps;
  if (m.frames == 0) {
    const double nx = std::max(1.0, std::round(box.length() / m_o.spacing)),
                 ny = std::max(1.0, std::round(box.height() / m_o.spacing));
    if (!(nx * ny <= 4e7))
      throw InputError(where + ": a grid of " + show(nx) + " x " + show(ny) + " nodes at spacing " + show(m_o.spacing) +
                       " d (at most 4e7; give a larger --spacing)");
    m.nx = static_cast<std::size_t>(nx);
    m.ny = static_cast<std::size_t>(ny);
    m.length = box.length();
    m.height = 0.0;
    m_total.reset(m.nx * m.ny);
    m_parts.resize(chunks);
  }
  const Grid grid(box, m.nx, m.ny, m_o.kernel, m_o.width);
  if (!(grid.reach() < 0.5 * std::min(box.length(), box.height())))
    throw InputError(where + ": the kernel reaches " + show(grid.reach()) + " d, not below half the cell's smaller side (" +
                     show(0.5 * std::min(box.length(), box.height())) + " d); give a smaller --width");
  const std::size_t nodes = m.nx * m.ny, n = frame.size(), c = frame.contacts.size();
  const double offset_rate = m_rate * box.height();  // dδ/dt = γ̇ H (docs/model.md)
  // Points along a branch: one every quarter of the kernel's width (w/4 of the Gaussian, a
  // quarter of Lucy's half cut-off), finer than the kernel varies.
  const double step = m_o.kernel == Kernel::gaussian ? 0.25 * m_o.width : 0.125 * m_o.width;
  std::string failure;
  std::size_t most_points = 0;
#pragma omp parallel for schedule(static, 1) reduction(max : most_points)
  for (std::size_t part = 0; part < chunks; ++part) {
    Sums& s = m_parts[part];
    s.reset(nodes);
    const Grid local(box, m.nx, m.ny, m_o.kernel, m_o.width);  // its scratch is this thread's
    Reach r;
    bool reached = true;
    for (std::size_t k = n * part / chunks; k < n * (part + 1) / chunks && reached; ++k) {
      const Vec2 p = frame.position[k], v = frame.velocity[k];
      const double mass = frame.mass[k], area = std::numbers::pi * frame.radius[k] * frame.radius[k];
      double kinetic[4];
      kinetic_tensor(frame, k, m_rate, kinetic);
      reached = local.reach_from(p, r);
      for (std::size_t e = 0; e < r.node.size(); ++e) {
        const std::size_t at = r.node[e];
        const double w = r.weight[e];
        s.nu[at] += w * area;
        s.rho[at] += w * mass;
        s.px[at] += w * mass * (v.x + r.row[e] * offset_rate);
        s.py[at] += w * mass * v.y;
        for (int q = 0; q < 4; ++q) s.kinetic[q][at] += w * kinetic[q];
      }
    }
    for (std::size_t e = c * part / chunks; e < c * (part + 1) / chunks && reached; ++e) {
      Vec2 dr;
      double stress[4];
      if (!contact_tensor(frame, e, dr, stress)) continue;
      const Vec2 a = frame.position[frame.contacts.i[e]];
      const double length = norm(dr);
      const auto points = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(length / step)));
      most_points = std::max(most_points, points);
      for (std::size_t t = 0; t < points && reached; ++t) {
        Vec2 q = a + ((t + 0.5) / points) * dr;
        box.wrap(q);
        reached = local.reach_from(q, r);
        for (std::size_t e2 = 0; e2 < r.node.size(); ++e2)
          for (int u = 0; u < 4; ++u) s.contact[u][r.node[e2]] += r.weight[e2] * stress[u] / points;
      }
    }
    if (!reached) {
#pragma omp critical
      failure = "no grid node within the kernel's reach " + show(grid.reach()) + " d of a point: the spacing " +
                show(m_o.spacing) + " d is too coarse for --width " + show(m_o.width);
    }
  }
  if (!failure.empty()) throw InputError(where + ": " + failure);
  Sums frame_sums = std::move(m_parts[0]);
  for (std::size_t part = 1; part < chunks; ++part) frame_sums.add(m_parts[part]);
  m.integral_error = std::max(m.integral_error, integral_error(frame, frame_sums, grid.node_area()));
  m.branch_points = std::max(m.branch_points, most_points);
  m_total.add(frame_sums);
  m.height += box.height();
  ++m.frames;
}

void CoarseGrainedFields::finish() {
  Maps& m = m_maps;
  if (m.frames == 0) throw InputError("no frame to coarse-grain");
  const std::size_t nodes = m.nx * m.ny;
  const double frames = static_cast<double>(m.frames);
  m.height /= frames;
  m.kernel = kernel_name(m_o.kernel);
  m.width = m_o.width;
  m.spacing = m_o.spacing;
  m.solid_fraction.resize(nodes);
  m.density.resize(nodes);
  m.velocity_x.resize(nodes);
  m.velocity_y.resize(nodes);
  for (int q = 0; q < 4; ++q) {
    m.kinetic_stress[q].resize(nodes);
    m.contact_stress[q].resize(nodes);
  }
  for (std::size_t k = 0; k < nodes; ++k) {
    m.solid_fraction[k] = m_total.nu[k] / frames;
    m.density[k] = m_total.rho[k] / frames;
    const bool mass = m_total.rho[k] > 0;
    m.velocity_x[k] = mass ? m_total.px[k] / m_total.rho[k] : NAN;
    m.velocity_y[k] = mass ? m_total.py[k] / m_total.rho[k] : NAN;
    for (int q = 0; q < 4; ++q) {
      m.kinetic_stress[q][k] = m_total.kinetic[q][k] / frames;
      m.contact_stress[q][k] = m_total.contact[q][k] / frames;
    }
  }
}

CoarseGrainedFields::Maps::Across CoarseGrainedFields::Maps::across() const {
  std::vector<double> sigma_xy(nx * ny), sigma_yy(nx * ny);
  for (std::size_t k = 0; k < sigma_xy.size(); ++k) {
    sigma_xy[k] = kinetic_stress[1][k] + contact_stress[1][k];
    sigma_yy[k] = kinetic_stress[3][k] + contact_stress[3][k];
  }
  const auto mean = [](const std::vector<double>& v) {
    double sum = 0;
    for (double x : v) sum += x;
    return sum / static_cast<double>(v.size());
  };
  const auto rows = [&](const std::vector<double>& v) {
    std::vector<double> row(ny, 0.0);
    for (std::size_t b = 0; b < ny; ++b)
      for (std::size_t a = 0; a < nx; ++a) row[b] += v[b * nx + a] / static_cast<double>(nx);
    return row;
  };
  Across out;
  out.s.resize(ny);
  for (std::size_t b = 0; b < ny; ++b) out.s[b] = (b + 0.5) / static_cast<double>(ny);
  out.solid_fraction = rows(solid_fraction);
  out.sigma_xy = rows(sigma_xy);
  out.sigma_yy = rows(sigma_yy);
  out.mean_solid_fraction = mean(solid_fraction);
  out.mean_sigma_xy = mean(sigma_xy);
  out.mean_sigma_yy = mean(sigma_yy);
  return out;
}

}  // namespace gs::analyze
