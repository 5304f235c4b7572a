#include "ara/core/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>

namespace ara::core {
namespace {

using Vec2 = Eigen::Vector2d;

std::string format_point(const Vec2& p) {
  std::ostringstream out;
  out << '(' << p.x() << ", " << p.y() << ')';
  return out.str();
}

// ---------------------------------------------------------------------------------------------------
// Exact orientation test. Every decision below (crossing, touching, ear, sector) goes through this one
// predicate, so they stay mutually consistent even for collinear or nearly collinear vertices, where a
// plain floating-point cross product can give contradictory signs for permutations of the same points.

struct TwoTerm {
  double hi;
  double lo;  // exact rounding error of hi
};

TwoTerm two_sum(double a, double b) {
  const double s = a + b;
  const double bv = s - a;
  const double av = s - bv;
  return {s, (a - av) + (b - bv)};
}

TwoTerm two_product(double a, double b) {
  const double p = a * b;
  return {p, std::fma(a, b, -p)};
}

// Sign of the determinant summed exactly as a floating-point expansion (Shewchuk's grow-expansion).
int orient_sign_exact(const Vec2& a, const Vec2& b, const Vec2& c) {
  const std::array<TwoTerm, 6> terms = {two_product(a.x(), b.y()),  two_product(-a.x(), c.y()),
                                        two_product(-c.x(), b.y()), two_product(-a.y(), b.x()),
                                        two_product(a.y(), c.x()),  two_product(b.x(), c.y())};
  std::array<double, 12> expansion{};
  std::size_t length = 0;
  const auto grow = [&](double value) {
    double q = value;
    for (std::size_t i = 0; i < length; ++i) {
      const TwoTerm s = two_sum(q, expansion[i]);
      expansion[i] = s.lo;
      q = s.hi;
    }
    expansion[length++] = q;
  };
  for (const TwoTerm& t : terms) {
    grow(t.lo);
    grow(t.hi);
  }
  // Components are non-overlapping and increasing in magnitude: the largest non-zero one has the sign.
  for (std::size_t i = length; i-- > 0;) {
    if (expansion[i] != 0.0) return expansion[i] > 0.0 ? 1 : -1;
  }
  return 0;
}

// +1 when a, b, c turn counter-clockwise, -1 clockwise, 0 collinear (exact).
int orient_sign(const Vec2& a, const Vec2& b, const Vec2& c) {
  // Shewchuk's error bound for the plain evaluation; only near-degenerate cases pay for the exact sum.
  constexpr double kEps = std::numeric_limits<double>::epsilon() / 2.0;
  constexpr double kBound = (3.0 + 16.0 * kEps) * kEps;
  const double left = (a.x() - c.x()) * (b.y() - c.y());
  const double right = (a.y() - c.y()) * (b.x() - c.x());
  const double det = left - right;
  const double bound = kBound * (std::abs(left) + std::abs(right));
  if (det > bound) return 1;
  if (det < -bound) return -1;
  return orient_sign_exact(a, b, c);
}

double cross(const Vec2& u, const Vec2& w) { return u.x() * w.y() - u.y() * w.x(); }

struct Box {
  double min_x = std::numeric_limits<double>::infinity();
  double min_y = std::numeric_limits<double>::infinity();
  double max_x = -std::numeric_limits<double>::infinity();
  double max_y = -std::numeric_limits<double>::infinity();

  void add(const Vec2& p) {
    min_x = std::min(min_x, p.x());
    min_y = std::min(min_y, p.y());
    max_x = std::max(max_x, p.x());
    max_y = std::max(max_y, p.y());
  }
  bool intersects(const Box& o) const {
    return min_x <= o.max_x && o.min_x <= max_x && min_y <= o.max_y && o.min_y <= max_y;
  }
  bool holds(const Vec2& p) const {
    return min_x <= p.x() && p.x() <= max_x && min_y <= p.y() && p.y() <= max_y;
  }
};

Box segment_box(const Vec2& a, const Vec2& b) {
  Box box;
  box.add(a);
  box.add(b);
  return box;
}

Box polygon_box(const Polygon2& poly) {
  Box box;
  for (const Vec2& p : poly) box.add(p);
  return box;
}

enum class Contact { none, touch, cross };

// How closed segments p1-p2 and q1-q2 meet: not at all, touching (an endpoint on the other segment or
// collinear overlap), or crossing at a single interior point.
Contact segment_contact(const Vec2& p1, const Vec2& p2, const Vec2& q1, const Vec2& q2) {
  if (!segment_box(p1, p2).intersects(segment_box(q1, q2))) return Contact::none;
  const int d1 = orient_sign(q1, q2, p1);
  const int d2 = orient_sign(q1, q2, p2);
  const int d3 = orient_sign(p1, p2, q1);
  const int d4 = orient_sign(p1, p2, q2);
  if (d1 * d2 < 0 && d3 * d4 < 0) return Contact::cross;
  // A collinear point is on the segment exactly when it is inside the segment's bounding box.
  if ((d1 == 0 && segment_box(q1, q2).holds(p1)) || (d2 == 0 && segment_box(q1, q2).holds(p2)) ||
      (d3 == 0 && segment_box(p1, p2).holds(q1)) || (d4 == 0 && segment_box(p1, p2).holds(q2))) {
    return Contact::touch;
  }
  return Contact::none;
}

double point_segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const Vec2 ap = p - a;
  const double t = len2 > 0.0 ? std::clamp(ap.dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (ap - t * ab).norm();  // relative to a, so a point on the edge gives (nearly) exactly 0
}

std::optional<std::string> vertex_error(const Polygon2& poly) {
  if (poly.size() < 3) {
    return "polygon has " + std::to_string(poly.size()) + " vertices, at least 3 are needed";
  }
  for (std::size_t i = 0; i < poly.size(); ++i) {
    if (!poly[i].allFinite()) return "vertex " + std::to_string(i) + " is not finite " + format_point(poly[i]);
  }
  return std::nullopt;
}

void require_polygon(const Polygon2& poly, std::string_view where) {
  if (const auto error = vertex_error(poly)) throw std::invalid_argument(std::string(where) + ": " + *error);
}

void require_point(const Vec2& p, std::string_view where) {
  if (!p.allFinite()) throw std::invalid_argument(std::string(where) + ": point is not finite " + format_point(p));
}

// Shoelace about the first vertex, which keeps precision for polygons far from the origin.
double shoelace(const Polygon2& poly) {
  double twice = 0.0;
  for (std::size_t i = 1; i + 1 < poly.size(); ++i) twice += cross(poly[i] - poly[0], poly[i + 1] - poly[0]);
  return 0.5 * twice;
}

bool contains_unchecked(const Polygon2& poly, const Vec2& p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2& a = poly[j];
    const Vec2& b = poly[i];
    // Half-open in y so a ray through a vertex counts it once; the exact side test makes the
    // answer consistent with the intersection tests.
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const int side = orient_sign(a, b, p);
      if (b.y() > a.y() ? side > 0 : side < 0) in = !in;
    }
  }
  return in;
}

double distance_unchecked(const Polygon2& poly, const Vec2& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    best = std::min(best, point_segment_distance(p, poly[j], poly[i]));
  }
  return best;
}

// True when any edge of `a` meets (crosses or touches) any edge of `b`.
bool edges_meet(const Polygon2& a, const Polygon2& b) {
  const Box box_b = polygon_box(b);
  for (std::size_t i = 0, pi = a.size() - 1; i < a.size(); pi = i++) {
    if (!segment_box(a[pi], a[i]).intersects(box_b)) continue;
    for (std::size_t k = 0, pk = b.size() - 1; k < b.size(); pk = k++) {
      if (segment_contact(a[pi], a[i], b[pk], b[k]) != Contact::none) return true;
    }
  }
  return false;
}

// ---------------------------------------------------------------------------------------------------
// Triangulation: the region becomes one weakly simple ring (outline counter-clockwise, holes clockwise,
// so the interior is always on the left) by cutting a bridge from each hole to a visible vertex and
// duplicating both bridge ends. Ears are then clipped from that ring.

struct Node {
  Vec2 p;
  int vertex;  // index into Triangulation::vertices
  int prev;
  int next;
};

int add_ring(std::vector<Node>& nodes, const Polygon2& poly, int first_vertex, bool reverse) {
  const int n = static_cast<int>(poly.size());
  const int base = static_cast<int>(nodes.size());
  for (int k = 0; k < n; ++k) {
    const int v = reverse ? n - 1 - k : k;
    nodes.push_back({poly[v], first_vertex + v, base + (k + n - 1) % n, base + (k + 1) % n});
  }
  return base;
}

// True when direction v->t lies strictly inside the interior angle at ring vertex v (interior on the
// left of prev->v->next). Strictness keeps bridges and diagonals off the ring's own edges.
bool in_open_sector(const Vec2& v, const Vec2& prev, const Vec2& next, const Vec2& t) {
  if (orient_sign(prev, v, next) > 0) {
    // Convex corner: strictly left of the outgoing edge and strictly right of the incoming one.
    return orient_sign(v, next, t) > 0 && orient_sign(v, t, prev) > 0;
  }
  // Reflex or straight corner: anywhere outside the closed exterior wedge from v->prev to v->next.
  return !(orient_sign(v, prev, t) >= 0 && orient_sign(v, t, next) >= 0);
}

// True when bridge `from`-`to` is blocked by ring edge a-b. Edges ending at a bridge end may touch it
// there, but must not run along it.
bool bridge_blocked(const Vec2& from, const Vec2& to, const Vec2& a, const Vec2& b) {
  const bool a_shared = a == from || a == to;
  const bool b_shared = b == from || b == to;
  if (a_shared && b_shared) return true;
  if (a_shared || b_shared) {
    const Vec2& s = a_shared ? a : b;
    const Vec2& y = a_shared ? b : a;
    const Vec2& x = s == from ? to : from;
    return orient_sign(s, x, y) == 0 && (x - s).dot(y - s) > 0.0;
  }
  return segment_contact(from, to, a, b) != Contact::none;
}

bool ring_blocks(const std::vector<Node>& nodes, int start, const Vec2& from, const Vec2& to) {
  const Box box = segment_box(from, to);
  int i = start;
  do {
    const Vec2& a = nodes[i].p;
    const Vec2& b = nodes[nodes[i].next].p;
    if (segment_box(a, b).intersects(box) && bridge_blocked(from, to, a, b)) return true;
    i = nodes[i].next;
  } while (i != start);
  return false;
}

int leftmost_node(const std::vector<Node>& nodes, int start) {
  int best = start;
  for (int i = nodes[start].next; i != start; i = nodes[i].next) {
    const Vec2& p = nodes[i].p;
    const Vec2& q = nodes[best].p;
    if (p.x() < q.x() || (p.x() == q.x() && p.y() < q.y())) best = i;
  }
  return best;
}

// Joins hole ring (at node m) into the main ring at node p: ... p -> m ... m' -> p' ...
void splice(std::vector<Node>& nodes, int p, int m) {
  const int p2 = static_cast<int>(nodes.size());
  const int m2 = p2 + 1;
  const int p_next = nodes[p].next;
  const int m_prev = nodes[m].prev;
  nodes.push_back({nodes[p].p, nodes[p].vertex, m2, p_next});
  nodes.push_back({nodes[m].p, nodes[m].vertex, m_prev, p2});
  nodes[p].next = m;
  nodes[m].prev = p;
  nodes[m_prev].next = m2;
  nodes[p_next].prev = p2;
}

// Bridges every hole into the ring that starts at `start`. Holes go in order of their leftmost vertex,
// so the holes still unjoined lie right of the current one: a visible vertex of the joined ring then
// always exists (the earcut argument). Candidates are tried nearest first and each bridge is checked
// against every edge, which keeps the choice valid in degenerate cases.
void bridge_holes(std::vector<Node>& nodes, int start, std::vector<int> hole_starts) {
  std::vector<int> hole_left(hole_starts.size());
  for (std::size_t h = 0; h < hole_starts.size(); ++h) hole_left[h] = leftmost_node(nodes, hole_starts[h]);
  std::vector<std::size_t> order(hole_starts.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t l, std::size_t r) {
    const Vec2& a = nodes[hole_left[l]].p;
    const Vec2& b = nodes[hole_left[r]].p;
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });

  std::vector<int> candidates;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const int m = hole_left[order[k]];
    const Vec2 mp = nodes[m].p;
    candidates.clear();
    int i = start;
    do {
      candidates.push_back(i);
      i = nodes[i].next;
    } while (i != start);
    std::sort(candidates.begin(), candidates.end(), [&](int l, int r) {
      const double dl = (nodes[l].p - mp).squaredNorm();
      const double dr = (nodes[r].p - mp).squaredNorm();
      return dl < dr || (dl == dr && l < r);
    });

    bool joined = false;
    for (const int p : candidates) {
      const Vec2& pp = nodes[p].p;
      if (!in_open_sector(pp, nodes[nodes[p].prev].p, nodes[nodes[p].next].p, mp)) continue;
      if (!in_open_sector(mp, nodes[nodes[m].prev].p, nodes[nodes[m].next].p, pp)) continue;
      if (ring_blocks(nodes, start, pp, mp)) continue;
      bool blocked = false;
      for (std::size_t r = k; r < order.size() && !blocked; ++r) {
        blocked = ring_blocks(nodes, hole_starts[order[r]], pp, mp);
      }
      if (blocked) continue;
      splice(nodes, p, m);
      joined = true;
      break;
    }
    if (!joined) {
      throw std::runtime_error("triangulate: found no bridge from hole " + std::to_string(order[k]) +
                               " to the outline (numerically degenerate region?)");
    }
  }
}

// True when the triangle prev(b), b, next(b) can be cut off: strictly convex at b, the new diagonal
// strictly inside the ring at both ends, and no other ring vertex in the closed triangle (copies of the
// triangle's own corners, made by bridging, are left to the sector tests). With `clear_turn` the turn
// at b must also be well away from straight, so near-degenerate slivers are only a last resort.
bool is_ear(const std::vector<Node>& nodes, int b, bool clear_turn) {
  const Node& nb = nodes[b];
  const Node& na = nodes[nb.prev];
  const Node& nc = nodes[nb.next];
  if (orient_sign(na.p, nb.p, nc.p) <= 0) return false;
  if (clear_turn) {
    constexpr double kMinSine = 1e-6;
    const Vec2 u = nb.p - na.p;
    const Vec2 w = nc.p - nb.p;
    if (cross(u, w) <= kMinSine * u.norm() * w.norm()) return false;
  }
  if (!in_open_sector(na.p, nodes[na.prev].p, nb.p, nc.p)) return false;
  if (!in_open_sector(nc.p, nb.p, nodes[nc.next].p, na.p)) return false;
  Box box;
  box.add(na.p);
  box.add(nb.p);
  box.add(nc.p);
  for (int q = nc.next; q != nb.prev; q = nodes[q].next) {
    const Vec2& p = nodes[q].p;
    if (!box.holds(p) || p == na.p || p == nb.p || p == nc.p) continue;
    if (orient_sign(na.p, nb.p, p) >= 0 && orient_sign(nb.p, nc.p, p) >= 0 && orient_sign(nc.p, na.p, p) >= 0) {
      return false;
    }
  }
  return true;
}

void clip_ears(std::vector<Node>& nodes, int start, std::vector<std::array<int, 3>>& triangles) {
  int remaining = static_cast<int>(nodes.size());
  triangles.reserve(static_cast<std::size_t>(remaining - 2));
  int ear = start;
  int stop = start;
  bool clear_turn = true;
  while (remaining > 3) {
    const int prev = nodes[ear].prev;
    const int next = nodes[ear].next;
    if (is_ear(nodes, ear, clear_turn)) {
      triangles.push_back({nodes[prev].vertex, nodes[ear].vertex, nodes[next].vertex});
      nodes[prev].next = next;
      nodes[next].prev = prev;
      --remaining;
      // Moving on (rather than re-testing `next` at once) avoids fans of slivers around one vertex.
      ear = nodes[next].next;
      stop = ear;
      clear_turn = true;
      continue;
    }
    ear = next;
    if (ear == stop) {
      if (clear_turn) {
        clear_turn = false;
        continue;
      }
      throw std::runtime_error("triangulate: ear clipping stalled with " + std::to_string(remaining) +
                               " vertices left (numerically degenerate region?)");
    }
  }
  const Node& b = nodes[ear];
  if (orient_sign(nodes[b.prev].p, b.p, nodes[b.next].p) <= 0) {
    throw std::runtime_error("triangulate: last triangle is degenerate (numerically degenerate region?)");
  }
  triangles.push_back({nodes[b.prev].vertex, b.vertex, nodes[b.next].vertex});
}

}  // namespace

double signed_area(const Polygon2& poly) {
  require_polygon(poly, "signed_area");
  return shoelace(poly);
}

double area(const Polygon2& poly) {
  require_polygon(poly, "area");
  return std::abs(shoelace(poly));
}

std::optional<std::string> simplicity_error(const Polygon2& poly) {
  if (auto error = vertex_error(poly)) return error;
  const std::size_t n = poly.size();
  const auto edge_name = [n](std::size_t e) {
    return std::to_string(e) + " (vertices " + std::to_string(e) + "-" + std::to_string((e + 1) % n) + ")";
  };
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    if (poly[i] == poly[j]) {
      return "edge " + std::to_string(i) + " has zero length: vertex " + std::to_string(j) + " repeats vertex " +
             std::to_string(i) + " " + format_point(poly[i]);
    }
  }
  // Adjacent edges share a vertex; they meet anywhere else only if they double back along each other.
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t mid = (i + 1) % n;
    const Vec2& a = poly[i];
    const Vec2& m = poly[mid];
    const Vec2& b = poly[(i + 2) % n];
    if (orient_sign(a, m, b) == 0 && (a - m).dot(b - m) > 0.0) {
      return "edges " + edge_name(i) + " and " + edge_name(mid) + " fold back on each other at vertex " +
             std::to_string(mid) + " " + format_point(m);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through vertex 0
      const Contact contact = segment_contact(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n]);
      if (contact != Contact::none) {
        return "edges " + edge_name(i) + " and " + edge_name(j) + (contact == Contact::cross ? " cross" : " touch");
      }
    }
  }
  if (shoelace(poly) == 0.0) return std::string("polygon has zero area");
  return std::nullopt;
}

bool contains(const Polygon2& poly, const Eigen::Vector2d& p) {
  require_polygon(poly, "contains");
  require_point(p, "contains");
  return contains_unchecked(poly, p);
}

double distance_to_boundary(const Polygon2& poly, const Eigen::Vector2d& p) {
  require_polygon(poly, "distance_to_boundary");
  require_point(p, "distance_to_boundary");
  return distance_unchecked(poly, p);
}

bool inside(const Polygon2& inner, const Polygon2& outer) {
  require_polygon(inner, "inside (inner)");
  require_polygon(outer, "inside (outer)");
  const Box box_in = polygon_box(inner);
  const Box box_out = polygon_box(outer);
  if (box_in.min_x <= box_out.min_x || box_in.max_x >= box_out.max_x || box_in.min_y <= box_out.min_y ||
      box_in.max_y >= box_out.max_y) {
    return false;  // a point strictly inside lies strictly within the outer bounding box
  }
  if (edges_meet(inner, outer)) return false;
  // With no edge contact every inner vertex is on the same side of the outer boundary: test one.
  return contains_unchecked(outer, inner.front());
}

bool overlaps(const Polygon2& a, const Polygon2& b) {
  require_polygon(a, "overlaps (a)");
  require_polygon(b, "overlaps (b)");
  if (!polygon_box(a).intersects(polygon_box(b))) return false;
  if (edges_meet(a, b)) return true;
  // No edge contact: they overlap only if one lies wholly inside the other.
  return contains_unchecked(b, a.front()) || contains_unchecked(a, b.front());
}

Eigen::AlignedBox2d Region::bounds() const {
  Eigen::AlignedBox2d box;
  for (const Eigen::Vector2d& v : outline) box.extend(v);
  return box;
}

double Region::area() const {
  double total = core::area(outline);
  for (const Polygon2& hole : holes) total -= core::area(hole);
  return total;
}

bool Region::contains(const Eigen::Vector2d& p) const {
  if (!core::contains(outline, p)) return false;
  return std::none_of(holes.begin(), holes.end(), [&](const Polygon2& hole) { return core::contains(hole, p); });
}

double Region::distance_to_boundary(const Eigen::Vector2d& p) const {
  double best = core::distance_to_boundary(outline, p);
  for (const Polygon2& hole : holes) best = std::min(best, core::distance_to_boundary(hole, p));
  return best;
}

std::optional<std::string> Region::validity_error() const {
  if (const auto error = simplicity_error(outline)) return "outline is not simple: " + *error;
  for (std::size_t i = 0; i < holes.size(); ++i) {
    if (const auto error = simplicity_error(holes[i])) return "hole " + std::to_string(i) + " is not simple: " + *error;
  }
  for (std::size_t i = 0; i < holes.size(); ++i) {
    if (!inside(holes[i], outline)) {
      return "hole " + std::to_string(i) + " is not inside the outline (it lies outside, crosses or touches it)";
    }
  }
  for (std::size_t i = 0; i < holes.size(); ++i) {
    for (std::size_t j = i + 1; j < holes.size(); ++j) {
      if (overlaps(holes[i], holes[j])) {
        return "holes " + std::to_string(i) + " and " + std::to_string(j) + " overlap or touch";
      }
    }
  }
  return std::nullopt;
}

Triangulation triangulate(const Region& region) {
  if (const auto error = region.validity_error()) throw std::invalid_argument("triangulate: " + *error);

  Triangulation out;
  std::size_t total = region.outline.size();
  for (const Polygon2& hole : region.holes) total += hole.size();
  out.vertices.reserve(total);
  out.vertices.insert(out.vertices.end(), region.outline.begin(), region.outline.end());

  std::vector<Node> nodes;
  nodes.reserve(total + 2 * region.holes.size());
  const int start = add_ring(nodes, region.outline, 0, shoelace(region.outline) < 0.0);
  std::vector<int> hole_starts;
  hole_starts.reserve(region.holes.size());
  for (const Polygon2& hole : region.holes) {
    const int first_vertex = static_cast<int>(out.vertices.size());
    out.vertices.insert(out.vertices.end(), hole.begin(), hole.end());
    hole_starts.push_back(add_ring(nodes, hole, first_vertex, shoelace(hole) > 0.0));
  }

  bridge_holes(nodes, start, std::move(hole_starts));
  clip_ears(nodes, start, out.triangles);
  return out;
}

}  // namespace ara::core
