// The contact term between surface primitives on the global vectors
// (issue 24): a Q1 box (clamped at x = 0) squashed along z until its top
// face comes within d_hat of its bottom face, so that the barrier acts
// between primitives of one body (self contact). Along random directions
// that leave the clamped dofs alone, the gradient against central
// differences of the value and the Hessian (in a matrix whose pattern is
// the cells' plus couplings()) against central differences of the
// gradient; the same on 2 ranks (unit_contact_surface_np2; 3 ranks pass
// too). Without self
// contact the one body has no pairs. The feasible step stops the top face
// before it meets the bottom one.

#include <vbe/energy/contact_candidates.h>
#include <vbe/energy/surface_contact_term.h>
#include <vbe/experiment/scene.h>
#include <vbe/fem/discretization.h>

#include <deal.II/dofs/dof_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>

#include <Epetra_CrsGraph.h>

#include "squashed_box.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <vector>

namespace
{
  using namespace vbe;

  using vbe_test::d_hat;
  using vbe_test::gap;
  using vbe_test::height;
  using Squashed = vbe_test::SquashedBox;

  TEST(SurfaceContactTerm, DerivativesSelfContact)
  {
    Squashed                     s;
    const SurfaceContactTerm<3>  term(s.disc, s.parameters, 1e6, true);
    VectorType                   g;
    MatrixType                   H;
    s.disc.reinit_vector(g);
    s.disc.reinit_matrix(H, term.couplings(s.u));
    const auto v =
      term.evaluate(s.u, EvaluationLevel::hessian, HessianProjection::none);
    ASSERT_TRUE(pattern_holds(v, H));
    add_contribution(v, &g, &H);
    g.compress(dealii::VectorOperation::add);
    H.compress(dealii::VectorOperation::add);
    ASSERT_TRUE(v.feasible);
    const double d_min = term.min_distance(s.u);
    ASSERT_GT(d_min, 0.0);
    ASSERT_LT(d_min, d_hat);
    ASSERT_GT(v.value, 0.0);

    vbe_test::expect_derivatives_match(
      s, g, H,
      [&](const VectorType &x, VectorType &gradient) {
        const auto c =
          term.evaluate(x, EvaluationLevel::gradient, HessianProjection::none);
        add_contribution(c, &gradient, nullptr);
        gradient.compress(dealii::VectorOperation::add);
        return c.value;
      },
      9, 5, 1e-12);
  }

  TEST(SurfaceContactTerm, NoPairsWithinOneBodyWithoutSelfContact)
  {
    Squashed                    s;
    const SurfaceContactTerm<3> term(s.disc, s.parameters, 1e6, false);
    EXPECT_TRUE(term.couplings(s.u).empty());
    EXPECT_EQ(
      term.evaluate(s.u, EvaluationLevel::value, HessianProjection::none).value,
      0.0);
  }

  // Squashing on by twice the gap along the same field: the top face
  // would pass through the bottom one at step 1/2; the feasible step
  // stops it before, and well after 0 (ACCD reports at about 0.9 of it).
  TEST(SurfaceContactTerm, FeasibleStepStopsBeforeTheBottom)
  {
    Squashed                    s;
    const SurfaceContactTerm<3> term(s.disc, s.parameters, 1e6, true);
    VectorType                  dx;
    s.disc.reinit_vector(dx);
    for (const auto dof : s.disc.owned_dofs)
      if (!s.disc.homogeneous_constraints.is_constrained(dof) &&
          s.component_of(dof) == 2)
        dx[dof] = s.u[dof] * 2 * gap / (height - gap); // z-scaled like u
    dx.compress(dealii::VectorOperation::insert);
    const double a = term.max_feasible_step(s.u, dx, 1.0);
    EXPECT_LT(a, 0.5 + 0.1);
    EXPECT_GT(a, 0.1);
    const auto x = term.positions(s.u);
    EXPECT_EQ(x.size(), term.surface().vertices.size());
  }
  // couplings_of from the distinct vertex pairs against the 144 entries
  // of every set, sorted and made unique (how it was made before): the
  // same entries, on the candidates within 2 d_hat of the squashed box
  // (2 layers, so the faces' couplings are not the cells') and on random
  // sets of surface vertices (repeated vertices, clamped ones).
  TEST(SurfaceContactTerm, CouplingsAreEverySetsEntries)
  {
    Squashed                    s(2);
    const SurfaceContactTerm<3> term(s.disc, s.parameters, 1e6, true);
    const auto                 &surface = term.surface();
    using Set                           = std::array<unsigned int, 4>;
    std::vector<Set> sets;
    const auto       x = term.positions(s.u);
    const auto       c = find_contact_candidates(surface, x, x, 2 * d_hat, true);
    for (const auto &[p, f] : c.vertex_face)
      sets.push_back({p, surface.faces[f][0], surface.faces[f][1],
                      surface.faces[f][2]});
    for (const auto &[a, b] : c.edge_edge)
      sets.push_back({surface.edges[a][0], surface.edges[a][1],
                      surface.edges[b][0], surface.edges[b][1]});
    ASSERT_GT(sets.size(), 10u);
    const auto n_candidates = sets.size();
    std::mt19937                                rng(7);
    std::uniform_int_distribution<unsigned int> vertex(
      0, surface.vertices.size() - 1);
    for (unsigned int k = 0; k < 300; ++k)
      sets.push_back({vertex(rng), vertex(rng), vertex(rng), vertex(rng)});
    sets.push_back({0, 0, 0, 0});

    const auto reference = [&](const std::vector<Set> &of) {
      const auto &dc = s.disc.homogeneous_constraints;
      std::vector<SurfaceContactTerm<3>::Coupling> entries;
      for (const auto &v : of)
        for (unsigned int a = 0; a < 12; ++a)
          {
            const auto row = surface.vertices[v[a / 3]].dofs[a % 3];
            if (dc.is_constrained(row) || !s.disc.owned_dofs.is_element(row))
              continue;
            for (unsigned int b = 0; b < 12; ++b)
              {
                const auto column = surface.vertices[v[b / 3]].dofs[b % 3];
                if (!dc.is_constrained(column))
                  entries.emplace_back(row, column);
              }
          }
      std::sort(entries.begin(), entries.end());
      entries.erase(std::unique(entries.begin(), entries.end()), entries.end());
      return entries;
    };
    const std::vector<Set> candidates(sets.begin(),
                                      sets.begin() + n_candidates);
    const auto             expected = reference(candidates);
    EXPECT_EQ(term.couplings_of(candidates), expected);
    EXPECT_EQ(term.couplings(s.u), expected);
    EXPECT_EQ(term.couplings_of(sets), reference(sets));
    EXPECT_TRUE(term.couplings_of({}).empty());
  }

  // reinit_matrix(m, extra) from the kept cells' pattern against the
  // pattern rebuilt from the DoFHandler with the extra entries (how it
  // was made before): the same rows, the same columns in the same order
  // of the column map, so the same matrix graph.
  TEST(SurfaceContactTerm, WidenedPatternIsTheRebuiltOne)
  {
    Squashed                    s(2);
    const SurfaceContactTerm<3> term(s.disc, s.parameters, 1e6, true);
    const auto                  extra = term.couplings(s.u);
    ASSERT_FALSE(dealii::Utilities::MPI::sum(extra.size(), MPI_COMM_WORLD) ==
                 0);
    const auto &disc = s.disc;
    dealii::DynamicSparsityPattern dsp(disc.relevant_dofs);
    dealii::DoFTools::make_sparsity_pattern(disc.dof_handler, dsp,
                                            disc.homogeneous_constraints,
                                            false);
    for (const auto &[row, column] : extra)
      dsp.add(row, column);
    dealii::SparsityTools::distribute_sparsity_pattern(
      dsp, disc.owned_dofs, MPI_COMM_WORLD, disc.relevant_dofs);
    dealii::TrilinosWrappers::SparsityPattern rebuilt;
    rebuilt.reinit(disc.owned_dofs, disc.owned_dofs, dsp, MPI_COMM_WORLD);

    MatrixType widened, cells;
    disc.reinit_matrix(widened, extra);
    disc.reinit_matrix(cells);
    const Epetra_CrsGraph &a = widened.trilinos_matrix().Graph();
    const Epetra_CrsGraph &b = rebuilt.trilinos_sparsity_pattern();
    EXPECT_GT(a.NumMyNonzeros(), cells.trilinos_matrix().Graph().NumMyNonzeros());
    ASSERT_EQ(a.NumMyRows(), b.NumMyRows());
    ASSERT_EQ(a.NumMyNonzeros(), b.NumMyNonzeros());
    ASSERT_EQ(a.ColMap().NumMyElements(), b.ColMap().NumMyElements());
    for (int k = 0; k < a.ColMap().NumMyElements(); ++k)
      ASSERT_EQ(a.ColMap().GID(k), b.ColMap().GID(k));
    for (int k = 0; k < a.RowMap().NumMyElements(); ++k)
      ASSERT_EQ(a.RowMap().GID(k), b.RowMap().GID(k));
    for (int row = 0; row < a.NumMyRows(); ++row)
      {
        int  na = 0, nb = 0;
        int *ia = nullptr, *ib = nullptr;
        a.ExtractMyRowView(row, na, ia);
        b.ExtractMyRowView(row, nb, ib);
        ASSERT_EQ(std::vector<int>(ia, ia + na), std::vector<int>(ib, ib + nb))
          << "row " << a.RowMap().GID(row);
      }
  }
} // namespace
