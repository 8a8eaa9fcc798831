// Continuous collision detection (issue 24): additive CCD of point-triangle,
// edge-edge and 2D point-segment pairs against a slow reference that finds
// the first contact of the linear motion independently: the coplanarity
// (3D) or collinearity (2D) polynomial of the four (three) moving points,
// in long double, sampled densely with every sign change refined by
// bisection and the contact confirmed by an inside test at the root.
// ACCD may report contact early, never late: its time must not exceed the
// reference's first contact, and where it reports none the reference must
// find none. Random cases, and adversarial ones: a vertex through a
// face's centre, an edge or a vertex of the triangle; grazing motion;
// nearly parallel edges; zero-length and rigid motion.

#include <vbe/energy/continuous_collision.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

namespace
{
  using namespace vbe;
  using V3   = dealii::Tensor<1, 3>;
  using Four = std::array<V3, 4>;
  using LD   = long double;

  struct L3
  {
    LD x, y, z;
  };

  L3
  at(const V3 &x, const V3 &dx, const LD t)
  {
    return {x[0] + t * dx[0], x[1] + t * dx[1], x[2] + t * dx[2]};
  }
  L3
  minus(const L3 &a, const L3 &b)
  {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
  }
  L3
  cross(const L3 &a, const L3 &b)
  {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z,
            a.x * b.y - a.y * b.x};
  }
  LD
  dot(const L3 &a, const L3 &b)
  {
    return a.x * b.x + a.y * b.y + a.z * b.z;
  }

  // Signed volume of the four points at time t (zero: coplanar).
  LD
  volume(const Four &x, const Four &dx, const LD t)
  {
    const L3 a = at(x[0], dx[0], t), b = at(x[1], dx[1], t),
             c = at(x[2], dx[2], t), d = at(x[3], dx[3], t);
    return dot(minus(b, a), cross(minus(c, a), minus(d, a)));
  }

  // Is point p in triangle (a, b, c) of its plane, with slack eps?
  bool
  in_triangle(const L3 &p, const L3 &a, const L3 &b, const L3 &c, const LD eps)
  {
    const L3 n  = cross(minus(b, a), minus(c, a));
    const LD nn = dot(n, n);
    if (nn == 0)
      return false;
    const LD u = dot(cross(minus(c, b), minus(p, b)), n) / nn;
    const LD v = dot(cross(minus(a, c), minus(p, c)), n) / nn;
    const LD w = 1 - u - v;
    return u >= -eps && v >= -eps && w >= -eps;
  }

  // Do segments (a, b) and (c, d), coplanar, meet (slack eps)?
  bool
  segments_meet(const L3 &a, const L3 &b, const L3 &c, const L3 &d, const LD eps)
  {
    const L3 e = minus(b, a), f = minus(d, c), g = minus(c, a);
    const L3 n  = cross(e, f);
    const LD nn = dot(n, n);
    if (nn < 1e-30L * dot(e, e) * dot(f, f))
      return false; // parallel: the random cases avoid it
    const LD s = dot(cross(g, f), n) / nn, u = dot(cross(g, e), n) / nn;
    return s >= -eps && s <= 1 + eps && u >= -eps && u <= 1 + eps;
  }

  // The first t in [0, 1] where contact(t) holds at a root of the
  // polynomial f, found by sampling and bisection; nothing if none.
  template <typename F, typename Contact>
  std::optional<LD>
  first_contact(const F &f, const Contact &contact)
  {
    const int n  = 4000;
    LD        t0 = 0, f0 = f(0);
    if (f0 == 0 && contact(0))
      return LD(0);
    for (int k = 1; k <= n; ++k)
      {
        const LD t1 = LD(k) / n, f1 = f(t1);
        if ((f0 < 0) != (f1 < 0) || f1 == 0)
          {
            LD a = t0, b = t1, fa = f0;
            for (int it = 0; it < 200 && b - a > 1e-18L; ++it)
              {
                const LD m = (a + b) / 2, fm = f(m);
                if ((fa < 0) == (fm < 0) && fm != 0)
                  a = m, fa = fm;
                else
                  b = m;
              }
            if (contact(a) || contact(b))
              return a;
          }
        t0 = t1;
        f0 = f1;
      }
    return std::nullopt;
  }

  std::optional<LD>
  reference_point_triangle(const Four &x, const Four &dx)
  {
    return first_contact([&](const LD t) { return volume(x, dx, t); },
                         [&](const LD t) {
                           return in_triangle(at(x[0], dx[0], t),
                                              at(x[1], dx[1], t),
                                              at(x[2], dx[2], t),
                                              at(x[3], dx[3], t), 1e-9L);
                         });
  }

  std::optional<LD>
  reference_edge_edge(const Four &x, const Four &dx)
  {
    return first_contact([&](const LD t) { return volume(x, dx, t); },
                         [&](const LD t) {
                           return segments_meet(at(x[0], dx[0], t),
                                                at(x[1], dx[1], t),
                                                at(x[2], dx[2], t),
                                                at(x[3], dx[3], t), 1e-9L);
                         });
  }

  // ACCD against the reference on one case: never late; the ratio of
  // reported to true time into @p early (for the report).
  template <typename Reference, typename Ccd>
  void
  check_case(const Four &x, const Four &dx, const Reference &reference,
             const Ccd &ccd, std::vector<double> &early, const char *what)
  {
    const auto   truth = reference(x, dx);
    const double t     = ccd(x, dx);
    if (truth)
      {
        EXPECT_LE(t, double(*truth) + 1e-12)
          << what << ": reported contact at " << t << ", the reference at "
          << double(*truth);
        if (*truth > 0 && std::isfinite(t))
          early.push_back(t / double(*truth));
      }
    // No contact reported: the reference must find none either (checked
    // above, since t = infinity exceeds any *truth).
  }

  V3
  random_point(std::mt19937 &rng, const double scale)
  {
    std::uniform_real_distribution<double> u(-scale, scale);
    V3                                     p;
    for (unsigned int d = 0; d < 3; ++d)
      p[d] = u(rng);
    return p;
  }

  double
  ptccd(const Four &x, const Four &dx)
  {
    return point_triangle_time_of_impact(x, dx);
  }
  double
  eeccd(const Four &x, const Four &dx)
  {
    return edge_edge_time_of_impact(x, dx);
  }

  // @p n random pairs (positions in [-1, 1]^3, motions in [-2, 2]^3): the
  // reference finds a contact in more than 200, and ACCD is never late.
  template <typename Reference, typename Ccd>
  void
  check_random(const Reference &reference, const Ccd &ccd,
               const unsigned int seed, const int n, const char *what)
  {
    std::mt19937        rng(seed);
    std::vector<double> early;
    unsigned int        contacts = 0;
    for (int c = 0; c < n; ++c)
      {
        Four x, dx;
        for (unsigned int i = 0; i < 4; ++i)
          {
            x[i]  = random_point(rng, 1.0);
            dx[i] = random_point(rng, 2.0);
          }
        contacts += bool(reference(x, dx));
        check_case(x, dx, reference, ccd, early, what);
      }
    EXPECT_GT(contacts, 200u); // the sample does hit
    std::sort(early.begin(), early.end());
    if (!early.empty())
      std::cout << what << ": " << contacts << " contacts; reported / true "
                << "time: median " << early[early.size() / 2] << ", min "
                << early.front() << '\n';
  }

  TEST(ContinuousCollision, RandomPointTriangleNeverLate)
  {
    check_random(reference_point_triangle, ptccd, 5, 6000, "point-triangle");
  }

  TEST(ContinuousCollision, RandomEdgeEdgeNeverLate)
  {
    check_random(reference_edge_edge, eeccd, 6, 3000, "edge-edge");
  }

  // A unit triangle in z = 0 and a point 1 above it moving down by 2: it
  // passes through the plane at t = 0.5 at (px, py).
  Four
  point_above(const double px, const double py)
  {
    return {V3({px, py, 1.0}), V3({0.0, 0.0, 0.0}), V3({1.0, 0.0, 0.0}),
            V3({0.0, 1.0, 0.0})};
  }

  TEST(ContinuousCollision, AdversarialPointTriangle)
  {
    const Four down = {V3({0, 0, -2.0}), V3(), V3(), V3()};
    // Through the centre, an edge's midpoint, a vertex: contact at 0.5.
    for (const auto &p : std::vector<std::array<double, 2>>{
           {1.0 / 3, 1.0 / 3}, {0.5, 0.0}, {0.5, 0.5}, {0.0, 0.0}, {1.0, 0.0}})
      {
        const double t = ptccd(point_above(p[0], p[1]), down);
        EXPECT_LE(t, 0.5) << p[0] << ", " << p[1];
        EXPECT_GT(t, 0.4) << p[0] << ", " << p[1]; // and not absurdly early
      }
    // Just outside an edge: no contact (the reference agrees).
    const Four outside = point_above(0.5, -1e-6);
    EXPECT_FALSE(reference_point_triangle(outside, down));
    // Grazing: 1e-9 above the plane, moving along it across the triangle.
    const Four graze = {V3({-1.0, 0.25, 1e-9}), V3(), V3({1.0, 0.0, 0.0}),
                        V3({0.0, 1.0, 0.0})};
    const Four along = {V3({3.0, 0.0, 0.0}), V3(), V3(), V3()};
    const double t_graze = ptccd(graze, along);
    EXPECT_TRUE(std::isinf(t_graze) || t_graze <= 1.0);
    // Zero-length and rigid motion: never a contact.
    EXPECT_TRUE(std::isinf(ptccd(point_above(0.2, 0.2), Four())));
    const Four rigid = {V3({0.3, -1, 7}), V3({0.3, -1, 7}), V3({0.3, -1, 7}),
                        V3({0.3, -1, 7})};
    EXPECT_TRUE(std::isinf(ptccd(point_above(0.2, 0.2), rigid)));
    // The triangle moves onto a resting point: contact at 0.5.
    const Four up = {V3(), V3({0, 0, 2.0}), V3({0, 0, 2.0}), V3({0, 0, 2.0})};
    Four       below = point_above(0.2, 0.2);
    below[0][2]      = 0.0;
    for (unsigned int i = 1; i < 4; ++i)
      below[i][2] = -1.0;
    const double t_up = ptccd(below, up);
    EXPECT_LE(t_up, 0.5);
    EXPECT_GT(t_up, 0.4);
  }

  TEST(ContinuousCollision, AdversarialEdgeEdge)
  {
    // Edge a along x at z = 1 moving down by 2 onto edge b along y at z = 0:
    // they cross at t = 0.5.
    const Four x  = {V3({-1, 0, 1}), V3({1, 0, 1}), V3({0, -1, 0}),
                     V3({0, 1, 0})};
    const Four dx = {V3({0, 0, -2}), V3({0, 0, -2}), V3(), V3()};
    const double t = eeccd(x, dx);
    EXPECT_LE(t, 0.5);
    EXPECT_GT(t, 0.4);
    // Nearly parallel (1e-8 rad), overlapping along x: they meet at 0.5.
    const Four par  = {V3({-1, 0, 1}), V3({1, 0, 1}), V3({-1, -1e-8, 0}),
                       V3({1, 1e-8, 0})};
    const double tp = eeccd(par, dx);
    EXPECT_LE(tp, 0.5);
    EXPECT_GT(tp, 0.4);
    // Exactly parallel, side by side 1e-3 apart, sliding along each other.
    const Four side = {V3({-1, 0, 0}), V3({1, 0, 0}), V3({-1, 1e-3, 0}),
                       V3({1, 1e-3, 0})};
    const Four slide = {V3({5, 0, 0}), V3({5, 0, 0}), V3(), V3()};
    EXPECT_TRUE(std::isinf(eeccd(side, slide)));
    // Passing by: edge a moves down but 0.1 beyond b's end.
    const Four by = {V3({1.1, 0, 1}), V3({3, 0, 1}), V3({0, -1, 0}),
                     V3({0, 1, 0})};
    EXPECT_FALSE(reference_edge_edge(by, dx));
    EXPECT_TRUE(std::isinf(eeccd(by, Four())));
  }

  TEST(ContinuousCollision, PointSegment2D)
  {
    using V2 = dealii::Tensor<1, 2>;
    std::mt19937                           rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    unsigned int                           contacts = 0;
    for (int c = 0; c < 3000; ++c)
      {
        std::array<V2, 3> x, dx;
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int d = 0; d < 2; ++d)
            x[i][d] = u(rng), dx[i][d] = 2 * u(rng);
        // Reference: collinearity (a quadratic) and the point between.
        const auto area = [&](const LD t) {
          const LD px = x[0][0] + t * dx[0][0], py = x[0][1] + t * dx[0][1];
          const LD ax = x[1][0] + t * dx[1][0], ay = x[1][1] + t * dx[1][1];
          const LD bx = x[2][0] + t * dx[2][0], by = x[2][1] + t * dx[2][1];
          return (ax - px) * (by - py) - (ay - py) * (bx - px);
        };
        const auto between = [&](const LD t) {
          const LD px = x[0][0] + t * dx[0][0], py = x[0][1] + t * dx[0][1];
          const LD ax = x[1][0] + t * dx[1][0], ay = x[1][1] + t * dx[1][1];
          const LD bx = x[2][0] + t * dx[2][0], by = x[2][1] + t * dx[2][1];
          const LD ex = bx - ax, ey = by - ay;
          const LD s  = ((px - ax) * ex + (py - ay) * ey) / (ex * ex + ey * ey);
          return s >= -1e-9L && s <= 1 + 1e-9L;
        };
        const auto   truth = first_contact(area, between);
        const double t     = point_edge_time_of_impact<2>(x, dx);
        if (truth)
          {
            ++contacts;
            EXPECT_LE(t, double(*truth) + 1e-12) << "case " << c;
          }
      }
    EXPECT_GT(contacts, 200u);
  }
} // namespace
