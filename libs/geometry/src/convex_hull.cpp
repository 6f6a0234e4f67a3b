// 2-D convex hull through CGAL: the only CGAL use of the footprint code.
#include "sphworks/geometry/convex_hull.hpp"

#include <CGAL/Convex_hull_traits_adapter_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/property_map.h>

#include <iterator>
#include <numeric>

namespace sphworks::geometry {

std::vector<std::size_t> convex_hull_2d(const std::vector<Eigen::Vector2d>& points) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Point = K::Point_2;
  using Traits = CGAL::Convex_hull_traits_adapter_2<K, CGAL::Pointer_property_map<Point>::type>;
  std::vector<Point> p;
  p.reserve(points.size());
  for (const auto& x : points) p.emplace_back(x.x(), x.y());
  // The hull of the indices, compared through the points: CGAL's documented way to get the
  // input indices back (Convex_hull_traits_adapter_2).
  std::vector<std::size_t> idx(points.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  std::vector<std::size_t> hull;
  CGAL::convex_hull_2(idx.begin(), idx.end(), std::back_inserter(hull),
                      Traits(CGAL::make_property_map(p)));
  return hull;
}

}  // namespace sphworks::geometry
