#pragma once
// 2-D convex hull (CGAL::convex_hull_2, Epick: exact predicates), for footprints such as a
// jet's landing zone seen from above. CGAL stays in convex_hull.cpp.
#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace sphworks::geometry {

/// Indices into `points` of the hull's vertices in counter-clockwise order; points on the
/// hull's edges are not vertices. Fewer than 3 non-collinear points give 0, 1 or 2 indices.
std::vector<std::size_t> convex_hull_2d(const std::vector<Eigen::Vector2d>& points);

}  // namespace sphworks::geometry
