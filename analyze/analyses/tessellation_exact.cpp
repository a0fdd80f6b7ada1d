// The radical tessellation again, with exact constructions: the accuracy reference for the
// Epick tessellation (tessellation.cpp), in its own translation unit because Epeck's lazy exact
// number types are slow to compile and only the tests and benchmarks call it.
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>
#include <CGAL/Regular_triangulation_vertex_base_2.h>
#include <CGAL/Triangulation_data_structure_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <cmath>

#include "error.hpp"
#include "tessellation.hpp"

namespace gs::analyze {

namespace {

using Exact = CGAL::Exact_predicates_exact_constructions_kernel;
using ExactVertex = CGAL::Triangulation_vertex_base_with_info_2<
    std::uint32_t, Exact, CGAL::Regular_triangulation_vertex_base_2<Exact>>;
using ExactTds = CGAL::Triangulation_data_structure_2<ExactVertex,
                                                      CGAL::Regular_triangulation_face_base_2<Exact>>;
using ExactRegular = CGAL::Regular_triangulation_2<Exact, ExactTds>;

}  // namespace

std::vector<double> exact_power_areas(const Frame& frame, double margin) {
  if (!(margin > 0) || !std::isfinite(margin))
    throw UsageError("exact tessellation margin must be > 0; got " + show(margin));
  std::vector<std::pair<Exact::Weighted_point_2, std::uint32_t>> points;
  for_each_copy(frame, margin, [&](std::size_t k, Vec2 r, std::uint32_t tag) {
    points.emplace_back(
        Exact::Weighted_point_2(Exact::Point_2(r.x, r.y), frame.radius[k] * frame.radius[k]), tag);
  });
  ExactRegular rt(points.begin(), points.end());  // spatially sorted insertion
  std::vector<double> areas(frame.size(), 0.0);
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) {
    if (v->info() & image_flag) continue;
    Exact::FT twice = 0;
    auto face = rt.incident_faces(v), done = face;
    Exact::Point_2 first, previous;
    bool started = false;
    do {
      if (rt.is_infinite(face))
        throw InputError("exact tessellation: a cell reaches the hull; margin " + show(margin) +
                         " is too small");
      const Exact::Point_2 c = rt.dual(face);
      if (started)
        twice += previous.x() * c.y() - previous.y() * c.x();
      else
        first = c;
      previous = c;
      started = true;
    } while (++face != done);
    twice += previous.x() * first.y() - previous.y() * first.x();
    areas[v->info()] = CGAL::to_double(twice / 2);
  }
  return areas;
}

}  // namespace gs::analyze
