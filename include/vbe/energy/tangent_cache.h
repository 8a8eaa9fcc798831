#pragma once

#include <vbe/energy/energy_term.h>
#include <vbe/material/material.h>
#include <vbe/material/tangent_projection.h>

#include <deal.II/base/tensor.h>
#include <deal.II/base/vectorization.h>

namespace vbe
{
  /**
   * The matrix-free Hessian's per-quadrature-point tangent cache
   * (MatrixFreeHessian): how one point's entries are written from a
   * material, applied to a displacement gradient, and expanded to the
   * dim^2 x dim^2 matrix. Two layouts: a CompactTangent's G, a, b, c
   * (dim^2 + 3 numbers), or the upper triangle of the full tangent
   * (dim^2 (dim^2 + 1) / 2). Each entry is a VectorizedArray: one lane per
   * cell of a batch.
   */
  namespace tangent_cache
  {
    using VA = dealii::VectorizedArray<double>;

    /** dP/dF at F, projected as the elastic term projects it. */
    template <int dim>
    dealii::Tensor<4, dim>
    point_tangent(const Material<dim>          &material,
                  const dealii::Tensor<2, dim> &F,
                  const HessianProjection       projection)
    {
      if (projection != HessianProjection::quadrature_point)
        return material.tangent(F);
      return material.has_analytic_projected_tangent() ?
               material.projected_tangent(F) :
               project_tangent_to_psd(material.tangent(F));
    }

    /** Writes @p lane of one point's cache entries @p t: the compact
     * tangent's G, a, b, c, or the upper triangle of the (projected)
     * tangent. */
    template <int dim>
    void
    cache_point_tangent(const Material<dim>          &model,
                        const dealii::Tensor<2, dim> &F,
                        const HessianProjection       projection,
                        const bool                    compact,
                        const unsigned int            lane,
                        VA                           *t)
    {
      constexpr unsigned int n = dim * dim;
      if (compact)
        {
          const CompactTangent<dim> A = model.compact_tangent(F);
          for (unsigned int I = 0; I < n; ++I)
            t[I][lane] = A.G[I / dim][I % dim];
          t[n][lane]     = A.a;
          t[n + 1][lane] = A.b;
          t[n + 2][lane] = A.c;
          return;
        }
      const dealii::Tensor<4, dim> A = point_tangent(model, F, projection);
      for (unsigned int I = 0; I < n; ++I)
        for (unsigned int K = I; K < n; ++K, ++t)
          (*t)[lane] = A[I / dim][I % dim][K / dim][K % dim];
    }

    /** o = A : g at one point from its cached entries @p t: G, a, b, c of
     * a CompactTangent if @p compact, the upper triangle of A otherwise. */
    template <int dim>
    void
    apply_point_tangent(const VA *t, const bool compact, const VA *g, VA *o)
    {
      constexpr unsigned int n = dim * dim;
      if (compact)
        {
          // a H + b G H^T G + c (G : H) G, with G H^T G = G T, T = H^T G.
          const VA *G = t;
          VA        trace = 0.0, T[n];
          for (unsigned int I = 0; I < n; ++I)
            trace += G[I] * g[I];
          for (unsigned int i = 0; i < dim; ++i)
            for (unsigned int J = 0; J < dim; ++J)
              {
                VA sum = 0.0;
                for (unsigned int k = 0; k < dim; ++k)
                  sum += g[k * dim + i] * G[k * dim + J];
                T[i * dim + J] = sum;
              }
          const VA volumetric = t[n + 2] * trace;
          for (unsigned int i = 0; i < dim; ++i)
            for (unsigned int J = 0; J < dim; ++J)
              {
                VA sum = 0.0;
                for (unsigned int k = 0; k < dim; ++k)
                  sum += G[i * dim + k] * T[k * dim + J];
                const unsigned int I = i * dim + J;
                o[I] = t[n] * g[I] + t[n + 1] * sum + volumetric * G[I];
              }
          return;
        }
      for (unsigned int I = 0; I < n; ++I)
        o[I] = 0.0;
      for (unsigned int I = 0; I < n; ++I)
        {
          o[I] += (*t) * g[I];
          ++t;
          for (unsigned int K = I + 1; K < n; ++K, ++t)
            {
              o[I] += (*t) * g[K];
              o[K] += (*t) * g[I];
            }
        }
    }

    /** A as the dim^2 x dim^2 matrix A[i dim + J][k dim + L] from the
     * entries apply_point_tangent reads. */
    template <int dim>
    void
    expand_point_tangent(const VA *t, const bool compact,
                         VA (&A)[dim * dim][dim * dim])
    {
      constexpr unsigned int n = dim * dim;
      if (!compact)
        {
          for (unsigned int I = 0; I < n; ++I)
            for (unsigned int K = I; K < n; ++K, ++t)
              A[I][K] = A[K][I] = *t;
          return;
        }
      const VA *G = t;
      for (unsigned int i = 0; i < dim; ++i)
        for (unsigned int J = 0; J < dim; ++J)
          for (unsigned int k = 0; k < dim; ++k)
            for (unsigned int L = 0; L < dim; ++L)
              A[i * dim + J][k * dim + L] =
                (i == k && J == L ? t[n] : VA(0.0)) +
                t[n + 1] * G[i * dim + L] * G[k * dim + J] +
                t[n + 2] * G[i * dim + J] * G[k * dim + L];
    }
  } // namespace tangent_cache
} // namespace vbe
