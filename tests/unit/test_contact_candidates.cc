// The broad phase of contact between bodies (issue 24): the candidate
// pairs equal, pair for pair, those of a brute-force O(n^2) oracle with its
// own swept boxes and exclusions (the spatial hash is exact on boxes, so
// the sets are asserted equal, not just one inside the other), on deformed
// box surfaces from a Discretization (3D Q1/Q2, 2D Q2), on two bodies made
// by translated copies, with fast-moving vertices and several d_hat. Also:
// every pair that comes within d_hat at sampled points and times is found
// (the promise itself), the exclusions with every box overlapping, the
// cross-component filter, invariance under a renumbering of vertices,
// faces and edges, repeated calls, bad input, and a printed timing on
// subdivided cube surfaces of ~1k, 10k and 100k triangles.

#include <vbe/energy/contact_candidates.h>
#include <vbe/experiment/scene.h>
#include <vbe/fem/contact_surface.h>
#include <vbe/fem/discretization.h>

#include <deal.II/base/mpi.h>

#include "box_scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>
#include <vector>

namespace
{
  using namespace vbe;
  using Pair = std::array<unsigned int, 2>;

  // ------------------------------------------------------------ surfaces

  template <int dim>
  ContactSurface<dim>
  box_surface(const unsigned int degree, const std::string &subdivisions)
  {
    const std::string upper = dim == 2 ? "1, 0.5" : "1, 0.5, 0.4";
    const std::string lower = dim == 2 ? "0, 0" : "0, 0, 0";
    const Scene       scene = vbe_test::neo_hookean_box(
        dim, degree, subdivisions + " : " + lower + " : " + upper + " : true");
    const Discretization<dim> disc(discretization_settings(scene),
                                   MPI_COMM_WORLD);
    return extract_contact_surface(disc, {});
  }

  // Every triangle edge once, sorted (what ContactSurface promises).
  std::vector<Pair>
  edges_of(const std::vector<std::array<unsigned int, 3>> &triangles)
  {
    std::set<Pair> edges;
    for (const auto &t : triangles)
      for (unsigned int a = 0; a < 3; ++a)
        edges.insert(Pair{
            {std::min(t[a], t[(a + 1) % 3]), std::max(t[a], t[(a + 1) % 3])}});
    return {edges.begin(), edges.end()};
  }

  // The unit cube's surface, m x m quads per side, two triangles each:
  // 12 m^2 triangles, built by hand so that the timing needs no mesh.
  ContactSurface<3>
  cube_surface(const unsigned int m)
  {
    ContactSurface<3>         s;
    const unsigned int        n = m + 1;
    std::vector<unsigned int> index(n * n * n, ~0u);
    auto vertex = [&](const unsigned int i, unsigned int j, unsigned int k) {
      unsigned int &id = index[(i * n + j) * n + k];
      if (id == ~0u)
        {
          id = s.vertices.size();
          ContactSurface<3>::Vertex v;
          v.X = dealii::Point<3>(double(i) / m, double(j) / m, double(k) / m);
          for (unsigned int d = 0; d < 3; ++d)
            v.dofs[d] = 3 * id + d;
          s.vertices.push_back(v);
        }
      return id;
    };
    for (unsigned int axis = 0; axis < 3; ++axis)
      for (const unsigned int side : {0u, m})
        for (unsigned int a = 0; a < m; ++a)
          for (unsigned int b = 0; b < m; ++b)
            {
              unsigned int q[4];
              for (unsigned int c = 0; c < 4; ++c)
                {
                  unsigned int ijk[3];
                  ijk[axis]           = side;
                  ijk[(axis + 1) % 3] = a + (c == 1 || c == 2);
                  ijk[(axis + 2) % 3] = b + (c >= 2);
                  q[c]                = vertex(ijk[0], ijk[1], ijk[2]);
                }
              s.faces.push_back({{q[0], q[1], q[2]}});
              s.faces.push_back({{q[0], q[2], q[3]}});
            }
    s.edges = edges_of(s.faces);
    s.component.assign(s.vertices.size(), 0);
    s.n_components = 1;
    return s;
  }

  // The surface and a copy of it as a second body (second component).
  template <int dim>
  ContactSurface<dim>
  with_copy(const ContactSurface<dim> &s)
  {
    ContactSurface<dim> two = s;
    const unsigned int  nv  = s.vertices.size();
    two.vertices.insert(
        two.vertices.end(), s.vertices.begin(), s.vertices.end());
    for (auto face : s.faces)
      {
        for (auto &v : face)
          v += nv;
        two.faces.push_back(face);
      }
    for (auto edge : s.edges)
      two.edges.push_back({{edge[0] + nv, edge[1] + nv}});
    for (const unsigned int c : s.component)
      two.component.push_back(c + s.n_components);
    two.n_components = 2 * s.n_components;
    return two;
  }

  // ------------------------------------------------------------ motions

  template <int dim> struct Step
  {
    std::vector<dealii::Point<dim>> x0, x1;
  };

  // x0: X (the second half of the vertices shifted by offset when
  // shift_second_half) plus noise of size jitter; x1: x0 plus a random
  // step of size step.
  template <int dim>
  Step<dim>
  random_step(const ContactSurface<dim>    &s,
              const double                  jitter,
              const double                  step,
              const unsigned int            seed,
              const dealii::Tensor<1, dim> &offset            = {},
              const bool                    shift_second_half = false)
  {
    std::mt19937                           rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Step<dim>                              m;
    for (unsigned int v = 0; v < s.vertices.size(); ++v)
      {
        dealii::Point<dim> p = s.vertices[v].X;
        if (shift_second_half && 2 * v >= s.vertices.size())
          p += offset;
        dealii::Point<dim> q;
        for (unsigned int d = 0; d < dim; ++d)
          {
            p[d] += jitter * u(rng);
            q[d] = p[d] + step * u(rng);
          }
        m.x0.push_back(p);
        m.x1.push_back(q);
      }
    return m;
  }

  // ------------------------------------------------------------ the oracle

  template <int dim, std::size_t n>
  AxisBox<dim>
  oracle_box(const std::array<unsigned int, n> &prim,
             const Step<dim>                   &m,
             const double                       d_hat)
  {
    AxisBox<dim> b;
    for (unsigned int d = 0; d < dim; ++d)
      {
        b.lower[d] = b.upper[d] = m.x0[prim[0]][d];
        for (const unsigned int v : prim)
          for (const double x : {m.x0[v][d], m.x1[v][d]})
            {
              b.lower[d] = std::min(b.lower[d], x);
              b.upper[d] = std::max(b.upper[d], x);
            }
        b.lower[d] -= d_hat / 2;
        b.upper[d] += d_hat / 2;
      }
    return b;
  }

  template <int dim>
  bool
  oracle_overlap(const AxisBox<dim> &a, const AxisBox<dim> &b)
  {
    for (unsigned int d = 0; d < dim; ++d)
      if (!(a.lower[d] <= b.upper[d] && b.lower[d] <= a.upper[d]))
        return false;
    return true;
  }

  template <int dim>
  ContactCandidates
  brute_force(const ContactSurface<dim> &s,
              const Step<dim>           &m,
              const double               d_hat,
              const bool                 self_contact)
  {
    ContactCandidates out;
    auto              same_body = [&](const unsigned int a, unsigned int b) {
      return !self_contact && s.component[a] == s.component[b];
    };
    for (unsigned int v = 0; v < s.vertices.size(); ++v)
      {
        const auto bv = oracle_box<dim, 1>({{v}}, m, d_hat);
        for (unsigned int f = 0; f < s.faces.size(); ++f)
          {
            const auto &face = s.faces[f];
            if (std::count(face.begin(), face.end(), v) == 0 &&
                !same_body(v, face[0]) &&
                oracle_overlap(bv, oracle_box(face, m, d_hat)))
              out.vertex_face.push_back({{v, f}});
          }
      }
    if (dim == 3)
      for (unsigned int a = 0; a < s.edges.size(); ++a)
        for (unsigned int b = a + 1; b < s.edges.size(); ++b)
          {
            const auto &ea = s.edges[a], &eb = s.edges[b];
            if (ea[0] != eb[0] && ea[0] != eb[1] && ea[1] != eb[0] &&
                ea[1] != eb[1] && !same_body(ea[0], eb[0]) &&
                oracle_overlap(oracle_box(ea, m, d_hat),
                               oracle_box(eb, m, d_hat)))
              out.edge_edge.push_back({{a, b}});
          }
    return out;
  }

  template <int dim>
  void
  expect_equal_to_oracle(const ContactSurface<dim> &s,
                         const Step<dim>           &m,
                         const double               d_hat,
                         const bool                 self_contact)
  {
    const auto found =
        find_contact_candidates(s, m.x0, m.x1, d_hat, self_contact);
    const auto oracle = brute_force(s, m, d_hat, self_contact);
    EXPECT_EQ(found.vertex_face, oracle.vertex_face)
        << "d_hat " << d_hat << ", " << found.vertex_face.size() << " vs "
        << oracle.vertex_face.size();
    EXPECT_EQ(found.edge_edge, oracle.edge_edge)
        << "d_hat " << d_hat << ", " << found.edge_edge.size() << " vs "
        << oracle.edge_edge.size();
    if (dim == 3)
      EXPECT_FALSE(oracle.vertex_face.empty() || oracle.edge_edge.empty());
    else
      EXPECT_FALSE(oracle.vertex_face.empty());
  }

  // ------------------------------------------------------------ the oracle
  // tests

  TEST(ContactCandidates, DeformedBoxMatchesBruteForce3D)
  {
    for (const unsigned int degree : {1u, 2u})
      {
        const auto s = box_surface<3>(degree, "4, 2, 2");
        for (unsigned int seed = 0; seed < 3; ++seed)
          for (const double d_hat : {0.0, 0.01, 0.05, 0.3})
            expect_equal_to_oracle(
                s, random_step(s, 0.03, 0.05, seed), d_hat, true);
      }
  }

  TEST(ContactCandidates, TwoBodiesMatchBruteForce3D)
  {
    const auto s = with_copy(box_surface<3>(1, "4, 2, 2"));
    // The copy overlaps the first box's end, then just clears it.
    for (const double shift : {0.8, 1.02})
      for (unsigned int seed = 0; seed < 3; ++seed)
        for (const double d_hat : {0.0, 0.02, 0.1})
          for (const bool self_contact : {true, false})
            expect_equal_to_oracle(
                s,
                random_step(s,
                            0.02,
                            0.05,
                            seed,
                            dealii::Point<3>(shift, 0.05, 0.0),
                            true),
                d_hat,
                self_contact);
  }

  TEST(ContactCandidates, RectanglesMatchBruteForce2D)
  {
    const auto one = box_surface<2>(2, "6, 3");
    const auto two = with_copy(one);
    for (unsigned int seed = 0; seed < 3; ++seed)
      for (const double d_hat : {0.0, 0.02, 0.1, 0.5})
        {
          expect_equal_to_oracle(
              one, random_step(one, 0.03, 0.08, seed), d_hat, true);
          for (const bool self_contact : {true, false})
            expect_equal_to_oracle(
                two,
                random_step(
                    two, 0.02, 0.04, seed, dealii::Point<2>(0.9, 0.1), true),
                d_hat,
                self_contact);
        }
    const auto m = random_step(two, 0.02, 0.04, 0);
    EXPECT_TRUE(
        find_contact_candidates(two, m.x0, m.x1, 0.1, true).edge_edge.empty());
  }

  // A few vertices sweep across the bodies. One goes far: its faces' and
  // its own boxes span about 10 cells per axis even though they raise the
  // mean size (the grid's oversized list, the query's full scan); four go
  // across both bodies (queries over many cells).
  TEST(ContactCandidates, FastMovingVerticesMatchBruteForce)
  {
    const auto s = with_copy(cube_surface(4));
    for (unsigned int seed = 0; seed < 3; ++seed)
      {
        auto m = random_step(
            s, 0.01, 0.02, seed, dealii::Point<3>(1.1, 0.0, 0.0), true);
        std::mt19937 rng(seed);
        for (unsigned int i = 0; i < 5; ++i)
          {
            const unsigned int v = rng() % s.vertices.size();
            m.x1[v] += i == 0 ? dealii::Point<3>(40.0, -30.0, 25.0)
                              : dealii::Point<3>(-2.0 + 0.3 * i, 1.5, 0.7 * i);
          }
        for (const double d_hat : {0.0, 0.05})
          {
            expect_equal_to_oracle(s, m, d_hat, true);
            expect_equal_to_oracle(s, m, d_hat, false);
          }
      }
  }

  // ------------------------------------------------------------ the promise

  // The smallest distance between sampled points of a vertex and a face
  // (or two edges) at sampled times: an upper bound of the true smallest
  // distance on the path, so a pair below d_hat here must be a candidate.
  template <std::size_t na, std::size_t nb>
  double
  sampled_distance(const std::array<unsigned int, na> &a,
                   const std::array<unsigned int, nb> &b,
                   const Step<3>                      &m)
  {
    const unsigned int k    = 4;
    double             best = 1e300;
    for (unsigned int it = 0; it <= k; ++it)
      {
        const double t  = double(it) / k;
        auto         at = [&](const unsigned int v) {
          return dealii::Point<3>((1 - t) * m.x0[v] + t * m.x1[v]);
        };
        // Barycentric samples (i, j, k - i - j) / k of up to 3 vertices.
        auto samples = [&](const auto &prim) {
          std::vector<dealii::Point<3>> ps;
          for (unsigned int i = 0; i <= k; ++i)
            for (unsigned int j = 0; j <= (prim.size() > 2 ? k - i : 0); ++j)
              {
                if (prim.size() == 1 && (i > 0 || j > 0))
                  continue;
                if (prim.size() == 2 && j > 0)
                  continue;
                dealii::Point<3> p;
                const double     w[3] = {
                        double(i) / k, double(j) / k, 1.0 - double(i + j) / k};
                if (prim.size() == 1)
                  p = at(prim[0]);
                else if (prim.size() == 2)
                  p = dealii::Point<3>(w[0] * at(prim[0]) +
                                       (1 - w[0]) * at(prim[1]));
                else
                  for (unsigned int c = 0; c < 3; ++c)
                    p += w[c] * at(prim[c]);
                ps.push_back(p);
              }
          return ps;
        };
        for (const auto &p : samples(a))
          for (const auto &q : samples(b))
            best = std::min(best, p.distance(q));
      }
    return best;
  }

  TEST(ContactCandidates, EveryPairWithinDHatOnThePathIsFound)
  {
    const auto s = with_copy(cube_surface(3));
    const auto m =
        random_step(s, 0.03, 0.1, 7, dealii::Point<3>(1.05, 0.2, 0.1), true);
    const double d_hat = 0.08;
    const auto   found = find_contact_candidates(s, m.x0, m.x1, d_hat, false);
    const std::set<Pair> vf(found.vertex_face.begin(), found.vertex_face.end());
    const std::set<Pair> ee(found.edge_edge.begin(), found.edge_edge.end());
    unsigned int         close_vf = 0, close_ee = 0;
    for (unsigned int v = 0; v < s.vertices.size(); ++v)
      for (unsigned int f = 0; f < s.faces.size(); ++f)
        if (s.component[v] != s.component[s.faces[f][0]] &&
            sampled_distance(std::array<unsigned int, 1>{{v}}, s.faces[f], m) <
                d_hat)
          {
            ++close_vf;
            EXPECT_EQ(vf.count({{v, f}}), 1u) << v << " " << f;
          }
    for (unsigned int a = 0; a < s.edges.size(); ++a)
      for (unsigned int b = a + 1; b < s.edges.size(); ++b)
        if (s.component[s.edges[a][0]] != s.component[s.edges[b][0]] &&
            sampled_distance(s.edges[a], s.edges[b], m) < d_hat)
          {
            ++close_ee;
            EXPECT_EQ(ee.count({{a, b}}), 1u) << a << " " << b;
          }
    // Not vacuous, and the boxes are a coarse bound: more candidates.
    EXPECT_GT(close_vf, 10u);
    EXPECT_GT(close_ee, 10u);
    EXPECT_GT(vf.size(), close_vf);
    EXPECT_GT(ee.size(), close_ee);
  }

  // ------------------------------------------------------------ exclusions

  // With d_hat larger than the body every box overlaps every other, so
  // the candidates are all pairs minus exactly the exclusions.
  TEST(ContactCandidates, ExclusionsAreExactlyTheAdjacentPairs)
  {
    const auto s = with_copy(cube_surface(3));
    const auto m = random_step(s, 0.01, 0.01, 3);
    for (const bool self_contact : {true, false})
      {
        const auto c =
            find_contact_candidates(s, m.x0, m.x1, 10.0, self_contact);
        const std::size_t nv = s.vertices.size(), nf = s.faces.size(),
                          ne = s.edges.size();
        // Per body: vertex-face pairs minus 3 per face, edge pairs minus
        // those sharing a vertex (sum over vertices of valence choose 2).
        std::vector<std::size_t> valence(nv, 0);
        for (const auto &e : s.edges)
          {
            ++valence[e[0]];
            ++valence[e[1]];
          }
        std::size_t sharing = 0;
        for (const std::size_t k : valence)
          sharing += k * (k - 1) / 2;
        if (self_contact)
          {
            EXPECT_EQ(c.vertex_face.size(), nv * nf - 3 * nf);
            EXPECT_EQ(c.edge_edge.size(), ne * (ne - 1) / 2 - sharing);
          }
        else
          {
            EXPECT_EQ(c.vertex_face.size(), nv * nf / 2);
            EXPECT_EQ(c.edge_edge.size(), ne * ne / 4);
          }
        for (const auto &[v, f] : c.vertex_face)
          {
            EXPECT_EQ(std::count(s.faces[f].begin(), s.faces[f].end(), v), 0);
            if (!self_contact)
              {
                EXPECT_NE(s.component[v], s.component[s.faces[f][0]]);
              }
          }
        for (const auto &[a, b] : c.edge_edge)
          {
            EXPECT_LT(a, b);
            const auto &ea = s.edges[a], &eb = s.edges[b];
            EXPECT_TRUE(ea[0] != eb[0] && ea[0] != eb[1] && ea[1] != eb[0] &&
                        ea[1] != eb[1]);
            if (!self_contact)
              {
                EXPECT_NE(s.component[ea[0]], s.component[eb[0]]);
              }
          }
      }
  }

  // ------------------------------------------------------------ determinism

  // Renumbers vertices, faces and edges at random, searches, maps the
  // pairs back: the same pairs as the original numbering.
  TEST(ContactCandidates, IndependentOfNumberingAndRepeatable)
  {
    const auto s = with_copy(box_surface<3>(2, "3, 2, 2"));
    const auto m =
        random_step(s, 0.02, 0.05, 11, dealii::Point<3>(0.9, 0.1, 0.0), true);
    const double              d_hat = 0.05;
    ContactCandidateFinder<3> finder;
    ContactCandidates         reference, again;
    finder.find(s, m.x0, m.x1, d_hat, true, reference);
    finder.find(s, m.x0, m.x1, d_hat, true, again);
    EXPECT_EQ(reference.vertex_face, again.vertex_face);
    EXPECT_EQ(reference.edge_edge, again.edge_edge);

    std::mt19937 rng(5);
    auto         permutation = [&](const std::size_t n) {
      std::vector<unsigned int> p(n);
      std::iota(p.begin(), p.end(), 0u);
      std::shuffle(p.begin(), p.end(), rng);
      return p;
    };
    const auto pv        = permutation(s.vertices.size()),
               pf        = permutation(s.faces.size()),
               pe        = permutation(s.edges.size());
    ContactSurface<3> r  = s;
    Step<3>           rm = m;
    for (unsigned int v = 0; v < pv.size(); ++v)
      {
        r.vertices[pv[v]]  = s.vertices[v];
        r.component[pv[v]] = s.component[v];
        rm.x0[pv[v]]       = m.x0[v];
        rm.x1[pv[v]]       = m.x1[v];
      }
    for (unsigned int f = 0; f < pf.size(); ++f)
      r.faces[pf[f]] = {
          {pv[s.faces[f][1]], pv[s.faces[f][2]], pv[s.faces[f][0]]}};
    for (unsigned int e = 0; e < pe.size(); ++e)
      r.edges[pe[e]] = {{std::min(pv[s.edges[e][0]], pv[s.edges[e][1]]),
                         std::max(pv[s.edges[e][0]], pv[s.edges[e][1]])}};
    ContactCandidates renumbered;
    finder.find(r, rm.x0, rm.x1, d_hat, true, renumbered);

    auto inverse = [](const std::vector<unsigned int> &p) {
      std::vector<unsigned int> q(p.size());
      for (unsigned int i = 0; i < p.size(); ++i)
        q[p[i]] = i;
      return q;
    };
    const auto        qv = inverse(pv), qf = inverse(pf), qe = inverse(pe);
    std::vector<Pair> vf, ee;
    for (const auto &[v, f] : renumbered.vertex_face)
      vf.push_back({{qv[v], qf[f]}});
    for (const auto &[a, b] : renumbered.edge_edge)
      ee.push_back({{std::min(qe[a], qe[b]), std::max(qe[a], qe[b])}});
    std::sort(vf.begin(), vf.end());
    std::sort(ee.begin(), ee.end());
    EXPECT_EQ(vf, reference.vertex_face);
    EXPECT_EQ(ee, reference.edge_edge);
    EXPECT_TRUE(std::is_sorted(renumbered.vertex_face.begin(),
                               renumbered.vertex_face.end()));
    EXPECT_TRUE(std::is_sorted(renumbered.edge_edge.begin(),
                               renumbered.edge_edge.end()));
  }

  TEST(ContactCandidates, RejectsBadInput)
  {
    const auto s        = cube_surface(2);
    const auto m        = random_step(s, 0.0, 0.0, 0);
    auto       short_x1 = m.x1;
    short_x1.pop_back();
    EXPECT_THROW(find_contact_candidates(s, m.x0, short_x1, 0.1, true),
                 std::invalid_argument);
    EXPECT_THROW(find_contact_candidates(s, m.x0, m.x1, -0.1, true),
                 std::invalid_argument);
    auto nan_x0  = m.x0;
    nan_x0[3][1] = std::nan("");
    EXPECT_THROW(find_contact_candidates(s, nan_x0, m.x1, 0.1, true),
                 std::invalid_argument);
    auto no_components = s;
    no_components.component.clear();
    EXPECT_THROW(find_contact_candidates(no_components, m.x0, m.x1, 0.1, false),
                 std::invalid_argument);
    EXPECT_NO_THROW(
        find_contact_candidates(no_components, m.x0, m.x1, 0.1, true));
    // An empty surface has no pairs.
    const ContactSurface<3> empty;
    const auto c = find_contact_candidates(empty, {}, {}, 0.1, true);
    EXPECT_TRUE(c.vertex_face.empty() && c.edge_edge.empty());
  }

  // ------------------------------------------------------------ scaling

  // Printed, never asserted (tests do not assert on wall time): cube
  // surfaces of 972, 10092 and 99372 triangles, a step of 0.2 h per
  // coordinate and d_hat = 0.1 h at mesh size h = 1 / m; the first call
  // allocates its buffers, the second reuses them.
  TEST(ContactCandidates, ScalingIsPrinted)
  {
    for (const unsigned int m : {9u, 29u, 91u})
      {
        const auto                s     = cube_surface(m);
        const double              h     = 1.0 / m;
        const auto                step  = random_step(s, 0.1 * h, 0.2 * h, m);
        const double              d_hat = 0.1 * h;
        ContactCandidateFinder<3> finder;
        ContactCandidates         c;
        double                    seconds[2];
        for (double &t : seconds)
          {
            const auto start = std::chrono::steady_clock::now();
            finder.find(s, step.x0, step.x1, d_hat, true, c);
            t = std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                              start)
                    .count();
          }
        std::cout << "[ scaling  ] " << s.faces.size() << " triangles, "
                  << s.edges.size() << " edges: " << c.vertex_face.size()
                  << " vertex-face, " << c.edge_edge.size()
                  << " edge-edge pairs in " << 1e3 * seconds[0]
                  << " ms (again: " << 1e3 * seconds[1] << " ms), "
                  << 1e9 * seconds[1] / s.faces.size() << " ns per triangle"
                  << std::endl;
        EXPECT_FALSE(c.vertex_face.empty());
      }
  }
} // namespace
