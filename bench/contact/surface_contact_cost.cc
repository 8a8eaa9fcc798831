// The cost of contact between bodies per Newton iteration (issue 24), part
// by part, against the elastic cell assembly of the same mesh: two Q1
// slabs, one pressed onto the other so that their facing surfaces are
// within d_hat everywhere. bench/contact/surface_cost.py runs it at three
// sizes and writes doc/results/surface_contact_cost.json and the table of
// doc/contact.md ("Cost of contact between bodies").
//
//   vbe_surface_contact_cost [--repeats R] [--self-contact] n [n ...]
//
// For each n: the bottom slab [0,1]^2 x [0,0.1] in n x n x 2 cells, the top
// one [0.05,0.95]^2 x [0,0.1] in n x n x 2 cells (so its vertices fall
// between the bottom's) placed 0.02 m above it (Mesh/Bodies) and moved
// down to 0.5 d_hat above it, every dof wrinkled by a uniform +-0.2 d_hat:
// every facing vertex at 0.1-0.9 d_hat. The step dx of the CCD moves the
// top slab 0.4 d_hat further down plus +-0.2 d_hat on every dof (a Newton
// step that the CCD cuts: some pairs would cross). One rank, one thread.
// Each part runs once untimed, then R times; the minimum and the median of
// the wall time (std::chrono::steady_clock) go to one JSON line per size on
// stdout.

#include <vbe/energy/contact_candidates.h>
#include <vbe/energy/continuous_collision.h>
#include <vbe/energy/elastic_term.h>
#include <vbe/energy/global_energy_term.h>
#include <vbe/energy/incremental_potential.h>
#include <vbe/energy/inertia_term.h>
#include <vbe/energy/pair_barrier.h>
#include <vbe/energy/surface_contact_term.h>
#include <vbe/experiment/scene.h>
#include <vbe/fem/discretization.h>
#include <vbe/material/material_registry.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/dofs/dof_tools.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace
{
  using namespace vbe;
  using Clock = std::chrono::steady_clock;

  constexpr double thickness = 0.1;  // of each slab
  constexpr double placed    = 0.02; // the gap in Mesh/Bodies

  Scene
  two_slabs(const unsigned int n)
  {
    const std::string k = std::to_string(n);
    Scene             s;
    s.file                = "surface-contact-cost";
    s.dimension           = 3;
    s.mesh.source         = "generator";
    s.mesh.generator_name = "subdivided_hyper_rectangle";
    MeshParameters::Body bottom, top;
    bottom.text = top.text = "bench";
    bottom.generator_name = top.generator_name = "subdivided_hyper_rectangle";
    bottom.generator_arguments = k + ", " + k + ", 2 : 0, 0, 0 : 1, 1, " +
                                 std::to_string(thickness) + " : true";
    top.generator_arguments = k + ", " + k + ", 2 : 0, 0, 0 : 0.9, 0.9, " +
                              std::to_string(thickness) + " : true";
    top.shift                  = {0.05, 0.05, thickness + placed};
    s.mesh.bodies              = {bottom, top};
    s.discretization.fe_degree = 1;
    MaterialParameters m;
    m.model                    = "neo_hookean";
    m.constants.youngs_modulus = 1e6;
    m.constants.poissons_ratio = 0.3;
    m.constants.density        = 1000;
    s.materials                = {m};
    s.boundary.clamped_ids     = {}; // free bodies: every row assembled
    return s;
  }

  struct Samples
  {
    double min = 0, median = 0;
  };

  // One untimed call, then @p repeats timed ones.
  Samples
  measure(const unsigned int repeats, const std::function<void()> &f)
  {
    f();
    std::vector<double> t;
    for (unsigned int r = 0; r < repeats; ++r)
      {
        const auto start = Clock::now();
        f();
        t.push_back(
            std::chrono::duration<double>(Clock::now() - start).count());
      }
    std::sort(t.begin(), t.end());
    const std::size_t m = t.size() / 2;
    return {t.front(), t.size() % 2 ? t[m] : 0.5 * (t[m - 1] + t[m])};
  }

  // The swept candidates' times of impact, as SurfaceContactTerm's CCD
  // (surface_contact_term.cc, time_of_impact) computes them.
  double
  narrow_ccd(const ContactSurface<3>             &s,
             const ContactCandidates             &c,
             const std::vector<dealii::Point<3>> &x0,
             const std::vector<dealii::Point<3>> &x1)
  {
    double t = std::numeric_limits<double>::infinity();
    std::array<dealii::Tensor<1, 3>, 4> y, dy;
    auto                                load = [&](const unsigned int *v) {
      for (unsigned int k = 0; k < 4; ++k)
        y[k] = x0[v[k]], dy[k] = x1[v[k]] - x0[v[k]];
    };
    for (const auto &[p, f] : c.vertex_face)
      {
        const unsigned int v[4] = {
            p, s.faces[f][0], s.faces[f][1], s.faces[f][2]};
        load(v);
        t = std::min(t, point_triangle_time_of_impact(y, dy));
      }
    for (const auto &[a, b] : c.edge_edge)
      {
        const unsigned int v[4] = {
            s.edges[a][0], s.edges[a][1], s.edges[b][0], s.edges[b][1]};
        load(v);
        t = std::min(t, edge_edge_time_of_impact(y, dy));
      }
    return t;
  }

  // The peak resident memory so far (VmHWM), in MB.
  double
  peak_memory_mb()
  {
    std::ifstream in("/proc/self/status");
    std::string   line;
    while (std::getline(in, line))
      if (line.rfind("VmHWM:", 0) == 0)
        return std::stod(line.substr(6)) / 1024.0;
    return -1;
  }

  class Json
  {
  public:
    template <typename T>
    void
    add(const std::string &key, const T &value)
    {
      out << (first ? "" : ", ") << '"' << key << "\": " << value;
      first = false;
    }
    void
    add(const std::string &key, const Samples &s)
    {
      std::ostringstream v;
      v.precision(6);
      v << "{\"min\": " << s.min << ", \"median\": " << s.median << "}";
      add(key, v.str());
    }
    std::string
    str() const
    {
      return "{" + out.str() + "}";
    }

  private:
    std::ostringstream out;
    bool               first = true;
  };

  void
  run(const unsigned int n, const unsigned int repeats, const bool self_contact)
  {
    const Scene             scene = two_slabs(n);
    const Discretization<3> disc(discretization_settings(scene),
                                 MPI_COMM_WORLD);
    ContactParameters parameters; // d_hat 1e-3 of the diagonal, kappa auto
    parameters.between_bodies = true;
    parameters.self_contact   = self_contact;
    const auto term           = std::make_shared<SurfaceContactTerm<3>>(
        disc,
        parameters,
        scene.materials[0].constants.youngs_modulus,
        self_contact);
    const double d_hat   = term->barrier_distance();
    const auto  &surface = term->surface();

    // The state and the step (see the head of the file).
    VectorType u, dx, chi;
    for (VectorType *v : {&u, &dx, &chi})
      disc.reinit_vector(*v);
    std::map<dealii::types::global_dof_index, dealii::Point<3>> support;
    dealii::DoFTools::map_dofs_to_support_points(
        disc.mapping, disc.dof_handler, support);
    std::vector<unsigned int> component(disc.dof_handler.n_dofs(), 0);
    {
      std::vector<dealii::types::global_dof_index> dofs(
          disc.fe.n_dofs_per_cell());
      for (const auto &cell : disc.dof_handler.active_cell_iterators())
        {
          cell->get_dof_indices(dofs);
          for (unsigned int i = 0; i < dofs.size(); ++i)
            component[dofs[i]] = disc.fe.system_to_component_index(i).first;
        }
    }
    std::mt19937                           rng(1);
    std::uniform_real_distribution<double> wrinkle(-0.2 * d_hat, 0.2 * d_hat);
    for (const auto dof : disc.owned_dofs)
      {
        const bool top = support.at(dof)[2] > thickness + 0.5 * placed;
        const bool z   = component[dof] == 2;
        u[dof]   = (top && z ? -(placed - 0.5 * d_hat) : 0.0) + wrinkle(rng);
        dx[dof]  = (top && z ? -0.4 * d_hat : 0.0) + wrinkle(rng);
        chi[dof] = u[dof];
      }
    for (VectorType *v : {&u, &dx, &chi})
      v->compress(dealii::VectorOperation::insert);

    // Elastic and inertia terms (the cells' part of E_n), and the same
    // potential with the surface term.
    IncrementalPotential<3> elastic(disc), full(disc);
    const std::map<dealii::types::material_id, double> rho = {{0, 1000.0}};
    const auto material = std::make_shared<ElasticTerm<3>>(
        std::map<dealii::types::material_id,
                 std::shared_ptr<const Material<3>>>{
            {0,
             create_material<3>("neo_hookean", scene.materials[0].constants)}});
    const auto inertia = std::make_shared<InertiaTerm<3>>(disc, rho, false);
    inertia->set_step(0.01, chi);
    for (auto *p : {&elastic, &full})
      {
        p->add_term(material);
        p->add_term(inertia);
      }
    full.add_global_term(term);

    Json json;
    json.add("n", n);
    json.add("self_contact", self_contact ? "true" : "false");
    json.add("repeats", repeats);
    json.add("dofs", disc.dof_handler.n_dofs());
    json.add("cells", disc.triangulation.n_active_cells());
    json.add("surface_vertices", surface.vertices.size());
    json.add("surface_triangles", surface.faces.size());
    json.add("surface_edges", surface.edges.size());
    json.add("d_hat", d_hat);

    // Broad phase: the state's pairs within d_hat (evaluate), within 2 d_hat
    // (couplings), and the step's swept pairs (CCD, d_hat = 0); each a
    // fresh finder as SurfaceContactTerm makes it, and the state's with a
    // kept finder.
    const auto                    x0 = term->positions(u);
    std::vector<dealii::Point<3>> x1(x0.size());
    {
      const auto step = term->positions(dx);
      for (std::size_t k = 0; k < x0.size(); ++k)
        x1[k] = x0[k] + (step[k] - surface.vertices[k].X);
    }
    ContactCandidates state, swept, wide;
    json.add("gather", measure(repeats, [&] { term->positions(u); }));
    json.add("broad_state", measure(repeats, [&] {
               state = find_contact_candidates(
                   surface, x0, x0, d_hat, self_contact);
             }));
    ContactCandidateFinder<3> finder;
    json.add("broad_state_kept_finder", measure(repeats, [&] {
               finder.find(surface, x0, x0, d_hat, self_contact, state);
             }));
    json.add("broad_swept", measure(repeats, [&] {
               swept =
                   find_contact_candidates(surface, x0, x1, 0.0, self_contact);
             }));
    json.add("broad_couplings", measure(repeats, [&] {
               wide = find_contact_candidates(
                   surface, x0, x0, 2 * d_hat, self_contact);
             }));
    json.add("candidates_vertex_face", state.vertex_face.size());
    json.add("candidates_edge_edge", state.edge_edge.size());
    json.add("swept_vertex_face", swept.vertex_face.size());
    json.add("swept_edge_edge", swept.edge_edge.size());
    json.add("wide_vertex_face", wide.vertex_face.size());
    json.add("wide_edge_edge", wide.edge_edge.size());

    // Narrow phase: distances, barrier, gradient (and the pair Hessians).
    const double   kappa = term->stiffness();
    PairBarrier<3> barrier;
    json.add("narrow_value_gradient", measure(repeats, [&] {
               barrier = evaluate_pair_barrier(surface,
                                               term->quadrature_weights(),
                                               state,
                                               x0,
                                               d_hat,
                                               kappa,
                                               false);
             }));
    json.add("narrow_hessian", measure(repeats, [&] {
               barrier = evaluate_pair_barrier(surface,
                                               term->quadrature_weights(),
                                               state,
                                               x0,
                                               d_hat,
                                               kappa,
                                               true);
             }));
    json.add("active_pairs", barrier.hessian.size());
    json.add("min_distance", barrier.min_distance);
    json.add("barrier_value", barrier.value);

    // CCD: the swept pairs' times of impact, and the whole feasible step
    // (gather, swept broad phase, CCD).
    double toi = 0;
    json.add("ccd_narrow", measure(repeats, [&] {
               toi = narrow_ccd(surface, swept, x0, x1);
             }));
    json.add("max_feasible_step", measure(repeats, [&] {
               toi = term->max_feasible_step(u, dx, 1.0);
             }));
    json.add("time_of_impact", toi);

    // The term's evaluations (gather, broad, narrow and its rows), the
    // rows alone (add_rows, with and without the pair projection), and
    // their addition into the Trilinos gradient and Hessian.
    json.add("term_value", measure(repeats, [&] {
               term->evaluate(
                   u, EvaluationLevel::value, HessianProjection::none);
             }));
    json.add("term_gradient", measure(repeats, [&] {
               term->evaluate(
                   u, EvaluationLevel::gradient, HessianProjection::none);
             }));
    GlobalContribution contribution;
    json.add("term_hessian", measure(repeats, [&] {
               contribution = term->evaluate(
                   u, EvaluationLevel::hessian, HessianProjection::none);
             }));
    json.add("term_hessian_projected", measure(repeats, [&] {
               term->evaluate(u,
                              EvaluationLevel::hessian,
                              HessianProjection::quadrature_point);
             }));
    json.add("add_rows", measure(repeats, [&] {
               GlobalContribution c;
               term->add_rows(barrier.gradient, barrier.hessian, false, c);
             }));
    json.add("add_rows_projected", measure(repeats, [&] {
               GlobalContribution c;
               term->add_rows(barrier.gradient, barrier.hessian, true, c);
             }));

    // Sparsity: the couplings, the widened pattern and matrix; the cells'
    // matrix for comparison.
    std::vector<GlobalEnergyTerm<3>::Coupling> extra;
    json.add("peak_memory_mb_before_couplings", peak_memory_mb());
    json.add("couplings",
             measure(repeats, [&] { extra = term->couplings(u); }));
    MatrixType H_cells, H;
    json.add("reinit_matrix_cells",
             measure(repeats, [&] { disc.reinit_matrix(H_cells); }));
    json.add("reinit_matrix_widened",
             measure(repeats, [&] { disc.reinit_matrix(H, extra); }));
    json.add("peak_memory_mb_after_couplings", peak_memory_mb());
    json.add("coupling_entries", extra.size());
    json.add("nonzeros_cells", H_cells.n_nonzero_elements());
    json.add("nonzeros_widened", H.n_nonzero_elements());

    VectorType g;
    disc.reinit_vector(g);
    bool holds = false;
    json.add("pattern_holds",
             measure(repeats, [&] { holds = pattern_holds(contribution, H); }));
    json.add("pattern_held", holds ? "true" : "false");
    json.add("add_contribution", measure(repeats, [&] {
               add_contribution(contribution, &g, &H);
               g.compress(dealii::VectorOperation::add);
               H.compress(dealii::VectorOperation::add);
             }));

    // The cells: elastic + inertia, value / gradient / Hessian; and the
    // whole potential with the surface term at Hessian level (the pattern
    // already widened, so no rebuild).
    json.add("elastic_value", measure(repeats, [&] {
               elastic.evaluate(u, EvaluationLevel::value, nullptr, nullptr);
             }));
    json.add("elastic_gradient", measure(repeats, [&] {
               elastic.evaluate(u, EvaluationLevel::gradient, &g, nullptr);
             }));
    json.add("elastic_hessian", measure(repeats, [&] {
               elastic.evaluate(u, EvaluationLevel::hessian, &g, &H_cells);
             }));
    json.add("elastic_feasible_step",
             measure(repeats, [&] { elastic.max_feasible_step(u, dx, 1.0); }));
    json.add("full_hessian", measure(repeats, [&] {
               full.evaluate(u, EvaluationLevel::hessian, &g, &H);
             }));
    json.add("full_pattern_rebuilds", full.pattern_rebuilds());
    std::cout << json.str() << std::endl;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  dealii::MultithreadInfo::set_thread_limit(1);
  unsigned int              repeats      = 5;
  bool                      self_contact = false;
  std::vector<unsigned int> sizes;
  for (int i = 1; i < argc; ++i)
    {
      const std::string a = argv[i];
      if (a == "--repeats" && i + 1 < argc)
        repeats = std::stoul(argv[++i]);
      else if (a == "--self-contact")
        self_contact = true;
      else
        sizes.push_back(std::stoul(a));
    }
  if (sizes.empty() || repeats == 0)
    {
      std::cerr << "usage: vbe_surface_contact_cost [--repeats R] "
                   "[--self-contact] n [n ...]\n";
      return 1;
    }
  for (const auto n : sizes)
    run(n, repeats, self_contact);
  return 0;
}
