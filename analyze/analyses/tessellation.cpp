#include "tessellation.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>
#include <CGAL/Regular_triangulation_vertex_base_2.h>
#include <CGAL/Triangulation_data_structure_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/spatial_sort.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>

#include <cmath>
#include <numbers>

#include "error.hpp"

namespace gs::analyze {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, Kernel,
                                                               CGAL::Regular_triangulation_vertex_base_2<Kernel>>;
/// Each face keeps its power vertex (the dual, computed once) and whether it was verified.
struct FaceData {
  double x = 0.0, y = 0.0;
  double need = -1.0;  ///< margin this cell vertex needs; < 0 until computed
};
using FaceBase = CGAL::Triangulation_face_base_with_info_2<FaceData, Kernel,
                                                           CGAL::Regular_triangulation_face_base_2<Kernel>>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Regular = CGAL::Regular_triangulation_2<Kernel, Tds>;
using Point = Kernel::Point_2;
using Weighted = Kernel::Weighted_point_2;

/// Reads the bare point of entry k, for CGAL's spatial sort of indices.
struct Weighted_map {
  using key_type = std::size_t;
  using value_type = Point;
  using reference = const Point&;
  using category = boost::readable_property_map_tag;
  const std::vector<std::pair<Kernel::Weighted_point_2, std::uint32_t>>* points;
  explicit Weighted_map(const std::vector<std::pair<Kernel::Weighted_point_2, std::uint32_t>>& p) : points(&p) {}
  friend reference get(const Weighted_map& m, std::size_t k) { return (*m.points)[k].first.point(); }
};

double polygon_area(const std::vector<Vec2>& p) {
  double twice = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) twice += cross(p[k], p[(k + 1) % p.size()]);
  return 0.5 * twice;
}

}  // namespace

struct RadicalTessellation::Impl {
  Regular triangulation;
  Regular::Vertex_handle hint;  ///< start of the next locate walk: grid queries are local
};

RadicalTessellation::RadicalTessellation(double margin) : m_impl(std::make_unique<Impl>()), m_margin(margin) {
  if (!(margin >= 0) || !std::isfinite(margin))
    throw UsageError("tessellation margin must be >= 0 (0: automatic); got " + show(margin));
}
RadicalTessellation::~RadicalTessellation() = default;
RadicalTessellation::RadicalTessellation(RadicalTessellation&&) noexcept = default;
RadicalTessellation& RadicalTessellation::operator=(RadicalTessellation&&) noexcept = default;


void RadicalTessellation::compute(const Frame& frame) {
  frame.validate();
  if (m_margin > 0) {
    const double needed = attempt(frame, m_margin);
    if (needed > m_margin)
      throw InputError("tessellation margin " + show(m_margin) + " too small to verify every cell " +
                       "of the frame at step " + std::to_string(frame.step) + " (needs " +
                       show(needed) + "); raise --margin or use 0 (automatic)");
    return;
  }
  // Automatic: start from the margin that served the first frame (frames of a run are alike,
  // so one insertion usually suffices) and widen to what the failed cells asked for. The start
  // is not moved by later frames: each frame's cells then depend on that frame alone, and are
  // the same whichever frames a tessellation saw before (frames tessellated in parallel).
  // Copies come from the rows above and below and three columns each side, which covers a
  // margin up to min(L, H) whatever δ ∈ [−L/2, L/2) is (3L − L/2 ≥ L + margin).
  const double limit = std::min(frame.box.length(), frame.box.height());
  double margin = m_auto_margin;
  for (int tries = 0;; ++tries) {
    margin = std::min(margin, limit);
    const double needed = attempt(frame, margin);
    if (needed <= margin) {
      if (!m_started) m_auto_margin = margin;
      m_started = true;
      return;
    }
    if (margin >= limit || tries > 8)
      throw InputError("frame at step " + std::to_string(frame.step) + ": cannot verify the " +
                       "tessellation within a margin of min(L, H) (needs margin " + show(needed) + ")");
    margin = std::max(1.1 * needed, 1.5 * margin);
  }
}

void RadicalTessellation::start_like(const RadicalTessellation& first) {
  m_auto_margin = first.m_auto_margin;
  m_started = first.m_started;
}

TessellationPool::TessellationPool(double margin, unsigned workers) {
  for (unsigned w = 0; w < std::max(1u, workers); ++w) m_workers.emplace_back(margin);
}

RadicalTessellation& TessellationPool::compute(const Frame& frame, unsigned worker) {
  RadicalTessellation& mine = m_workers.at(worker);
  mine.compute(frame);
  if (!m_started) {
    for (auto& other : m_workers) other.start_like(mine);
    m_started = true;
  }
  return mine;
}

double RadicalTessellation::attempt(const Frame& frame, double margin) {
  const Box& box = frame.box;
  const double length = box.length(), height = box.height(), m = margin;
  m_used_margin = margin;
  const std::size_t n = frame.size();
  std::vector<std::pair<Weighted, std::uint32_t>> points;
  points.reserve(n + n / 2);
  double max_radius = 0.0;
  for (std::size_t k = 0; k < n; ++k) max_radius = std::max(max_radius, frame.radius[k]);
  for_each_copy(frame, m, [&](std::size_t k, Vec2 r, std::uint32_t tag) {
    points.emplace_back(Weighted(Point(r.x, r.y), frame.radius[k] * frame.radius[k]), tag);
  });
  m_images = points.size() - n;
  Regular& rt = m_impl->triangulation;
  rt.clear();
  m_impl->hint = Regular::Vertex_handle();
  // Spatially sorted insertion, each point starting its walk from the previous one.
  std::vector<std::size_t> order(points.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  using Traits = CGAL::Spatial_sort_traits_adapter_2<Kernel, Weighted_map>;
  CGAL::spatial_sort(order.begin(), order.end(), Traits(Weighted_map(points)));
  Regular::Face_handle hint;
  for (std::size_t k : order) {
    const auto v = rt.insert(points[k].first, hint);
    if (v != Regular::Vertex_handle()) {
      v->info() = points[k].second;
      hint = v->face();
    }
  }

  m_areas.assign(n, 0.0);
  m_solid_fractions.assign(n, 0.0);
  std::vector<bool> seen(n, false);
  std::vector<Vec2> polygon;
  double needed = 0.0;  // the margin that every cell's verification asks for
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) {
    if (v->info() & image_flag) continue;
    const std::uint32_t k = v->info();
    seen[k] = true;
    polygon.clear();
    auto face = rt.incident_faces(v), done = face;
    do {
      if (rt.is_infinite(face)) {
        needed = std::max(needed, 2.0 * m);  // the cell reaches the hull: much too narrow
        continue;
      }
      FaceData& data = face->info();
      if (data.need < 0) {
        const Point c = rt.dual(face);
        const Vec2 centre{c.x(), c.y()};
        // A point missing from the copies changes this cell vertex only if its power distance
        // to the centre is below ρ², ρ the power radius of the face's orthogonal circle; with
        // weights ≤ r_max² that needs it within sqrt(ρ² + r_max²) of the centre.
        const Vec2 p{v->point().point().x(), v->point().point().y()};
        const double reach = std::sqrt(std::max(0.0, norm2(centre - p) - v->point().weight()) +
                                       max_radius * max_radius);
        data = {centre.x, centre.y,
                std::max({-(centre.x - reach), centre.x + reach - length, -(centre.y - reach),
                          centre.y + reach - height, 0.0})};
      }
      needed = std::max(needed, data.need);
      polygon.push_back({data.x, data.y});
    } while (++face != done);
    m_areas[k] = polygon.size() >= 3 ? polygon_area(polygon) : 0.0;
  }
  if (needed > m) return needed;
  m_hidden = 0;
  double total = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!seen[k]) {
      ++m_hidden;
      continue;
    }
    total += m_areas[k];
    m_solid_fractions[k] = std::numbers::pi * frame.radius[k] * frame.radius[k] / m_areas[k];
  }
  m_area_error = std::abs(total - box.area()) / box.area();
  if (!(m_area_error < 1e-10))
    throw InputError("frame at step " + std::to_string(frame.step) + ": power-cell areas sum to " +
                     show(total) + ", not L H = " + show(box.area()));
  return needed;
}

std::vector<RadicalTessellation::Neighbour> RadicalTessellation::neighbours(const Frame& frame) const {
  const Regular& rt = m_impl->triangulation;
  std::vector<Neighbour> out;
  out.reserve(3 * frame.size());
  for (auto e = rt.finite_edges_begin(); e != rt.finite_edges_end(); ++e) {
    auto u = e->first->vertex(Regular::cw(e->second));
    auto v = e->first->vertex(Regular::ccw(e->second));
    if (u->info() & image_flag) std::swap(u, v);
    if (u->info() & image_flag) continue;  // both ends are copies: outside the primary cell
    const std::uint32_t j = v->info() & ~image_flag;
    const Vec2 at{v->point().point().x(), v->point().point().y()};
    out.push_back({u->info(), j, frame.box.shift_between(frame.position[j], at)});
  }
  return out;
}

std::size_t RadicalTessellation::locate(Vec2 r) const {
  // Greedy descent of the power distance over the regular triangulation, from the last answer.
  // It reaches the minimum: a power cell is the intersection of the half-planes of its
  // triangulation neighbours, so a point outside the cell of v has a neighbour of v with a
  // smaller power distance.
  Impl& impl = *m_impl;
  const Regular& rt = impl.triangulation;
  auto power = [&](Regular::Vertex_handle v) {
    const auto& w = v->point();
    const double dx = w.point().x() - r.x, dy = w.point().y() - r.y;
    return dx * dx + dy * dy - w.weight();
  };
  Regular::Vertex_handle v = impl.hint;
  if (v == Regular::Vertex_handle()) v = rt.finite_vertices_begin();
  double best = power(v);
  for (bool improved = true; improved;) {
    improved = false;
    auto u = rt.incident_vertices(v), done = u;
    do {
      if (rt.is_infinite(u)) continue;
      const double d = power(u);
      if (d < best) {
        best = d;
        v = u;
        improved = true;
        break;
      }
    } while (++u != done);
  }
  impl.hint = v;
  return v->info() & ~image_flag;
}

std::vector<double> brute_force_power_areas(const Frame& frame) {
  const Box& box = frame.box;
  const std::size_t n = frame.size();
  std::vector<double> areas(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 pi = frame.position[i];
    const double wi = frame.radius[i] * frame.radius[i];
    // Start from a square certainly containing the cell, then clip by every half-plane
    // |x − p_i|² − w_i ≤ |x − q|² − w_q over the images q of all other grains (and of i itself).
    const double big = 2.0 * (box.length() + box.height());
    std::vector<Vec2> poly{{pi.x - big, pi.y - big}, {pi.x + big, pi.y - big},
                           {pi.x + big, pi.y + big}, {pi.x - big, pi.y + big}};
    for (std::size_t j = 0; j < n && !poly.empty(); ++j)
      box.for_each_image(2, 2, [&](ImageShift t) {
          if (j == i && t == ImageShift{}) return;
          if (poly.empty()) return;
          const Vec2 q = box.image(frame.position[j], t);
          const double wq = frame.radius[j] * frame.radius[j];
          // Half-plane: 2 x·(q − p_i) ≤ |q|² − |p_i|² − w_q + w_i.
          const Vec2 normal = 2.0 * (q - pi);
          const double bound = norm2(q) - norm2(pi) - wq + wi;
          std::vector<Vec2> clipped;
          for (std::size_t k = 0; k < poly.size(); ++k) {
            const Vec2 s = poly[k], e = poly[(k + 1) % poly.size()];
            const double fs = dot(normal, s) - bound, fe = dot(normal, e) - bound;
            if (fs <= 0) clipped.push_back(s);
            if ((fs < 0) != (fe < 0) && fs != fe) clipped.push_back(s + (fs / (fs - fe)) * (e - s));
          }
          poly = std::move(clipped);
          if (poly.size() < 3) poly.clear();
        });
    areas[i] = poly.empty() ? 0.0 : polygon_area(poly);
  }
  return areas;
}

TessellatedFrame tessellated_frame(const RadicalTessellation& t) {
  return TessellatedFrame{t.solid_fractions(), t.hidden_count(), t.area_error(), t.used_margin()};
}

void TessellationStatistics::add(const TessellatedFrame& frame) {
  TessellationSummary& s = m_summary;
  ++s.frames;
  s.hidden_grains += frame.hidden;
  s.max_area_error = std::max(s.max_area_error, frame.area_error);
  s.margin = frame.margin;
  double sum = 0;
  for (double nu : frame.solid_fractions) {
    sum += nu;
    if (nu > 0) s.min_local_solid_fraction = std::min(s.min_local_solid_fraction, nu);
    s.max_local_solid_fraction = std::max(s.max_local_solid_fraction, nu);
  }
  m_mean_sum += sum / double(frame.solid_fractions.size());
}

TessellationSummary TessellationStatistics::summary() const {
  if (m_summary.frames == 0) throw InputError("no frame to tessellate");
  TessellationSummary s = m_summary;
  s.mean_local_solid_fraction = m_mean_sum / double(s.frames);
  return s;
}

}  // namespace gs::analyze
