// CasADi C of *Pinocchio's* algorithms, for the `CasADi-C (Pinocchio)` column of
// benches/compare/run.sh: Pinocchio 4.1's templates (headers of the `pin` wheel) run on
// `casadi::SX` (headers and libcasadi of the `casadi` wheel; pinocchio/autodiff/casadi.hpp), the
// resulting expressions go through CasADi's common-subexpression elimination (`cse`, the best that
// CasADi can do with them) and `casadi::CodeGenerator` writes one C file per function, with the
// same names, inputs and outputs as the C generated from our graphs, so that casadi_bench.c times
// both alike:
//   pinocchio_casadi_gen MODEL.txt OUTDIR   -> OUTDIR/<function>.{c,h}, OUTDIR/ops.tsv
// ops.tsv: function, flops before cse, flops after cse (the flops of the generated C), counted as
// tests/casadi/crosscheck.py counts them (every instruction but inputs, outputs, constants).
// Pinocchio's algorithms as the Pinocchio column calls them: computeCentroidalMap, dccrba,
// computeCentroidalMomentum, centerOfMass, crba (upper triangle; the lower one is the same
// expressions), rnea, aba (armature included in the last three, as in ours).
#include <casadi/casadi.hpp>
#include <pinocchio/autodiff/casadi.hpp>

#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/center-of-mass.hpp>
#include <pinocchio/algorithm/centroidal.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>

#include <fstream>
#include <vector>

#define PROGRAM_NAME "pinocchio_casadi_gen"
#include "pinocchio_model.hpp"

namespace pin = pinocchio;
using SX = casadi::SX;
using ADModel = pin::ModelTpl<SX>;
using ADData = ADModel::Data;
using ADVector = Eigen::Matrix<SX, Eigen::Dynamic, 1>;

static ADVector eigen_of(const SX& x) {
  ADVector out(x.size1());
  pin::casadi::copy(x, out);
  return out;
}

template <class M>
static SX sx_of(const Eigen::MatrixBase<M>& m) {
  SX out(m.rows(), m.cols());
  pin::casadi::copy(m.derived(), out);
  return casadi::SX::densify(out);
}

static casadi_int flops(const casadi::Function& f) {
  casadi_int n = 0;
  for (casadi_int k = 0; k < f.n_instructions(); ++k) {
    casadi_int op = f.instruction_id(k);
    if (op != casadi::OP_INPUT && op != casadi::OP_OUTPUT && op != casadi::OP_CONST &&
        op != casadi::OP_PARAMETER)
      ++n;
  }
  return n;
}

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: pinocchio_casadi_gen MODEL.txt OUTDIR\n");
    return 2;
  }
  const pin::Model model = load_model(argv[1]);
  const std::string dir = std::string(argv[2]) + "/";
  const ADModel ad = model.cast<SX>();
  const SX q = SX::sym("q", model.nq), v = SX::sym("v", model.nv), a = SX::sym("a", model.nv),
           tau = SX::sym("tau", model.nv);
  const ADVector q_ = eigen_of(q), v_ = eigen_of(v), a_ = eigen_of(a), tau_ = eigen_of(tau);

  struct Out {
    std::string name;
    std::vector<SX> in;
    std::vector<std::string> in_names;
    std::vector<SX> out;
    std::vector<std::string> out_names;
  };
  std::vector<Out> all;
  {
    ADData d(ad);
    all.push_back({"centroidal_map", {q}, {"q"}, {sx_of(pin::computeCentroidalMap(ad, d, q_))}, {"out"}});
  }
  {
    ADData d(ad);
    pin::dccrba(ad, d, q_, v_);
    all.push_back({"centroidal_map_time_variation", {q, v}, {"q", "v"}, {sx_of(d.dAg)}, {"out"}});
    all.push_back({"centroidal_map_and_time_variation", {q, v}, {"q", "v"}, {sx_of(d.Ag), sx_of(d.dAg)},
                   {"map", "rate"}});
  }
  {
    ADData d(ad);
    all.push_back({"centroidal_momentum", {q, v}, {"q", "v"},
                   {sx_of(pin::computeCentroidalMomentum(ad, d, q_, v_).toVector())}, {"out"}});
  }
  {
    ADData d(ad);
    all.push_back({"center_of_mass", {q}, {"q"}, {sx_of(pin::centerOfMass(ad, d, q_, false))}, {"out"}});
  }
  {
    ADData d(ad);
    pin::crba(ad, d, q_);
    ADData::MatrixXs M = d.M;
    M.triangularView<Eigen::StrictlyLower>() = M.transpose().triangularView<Eigen::StrictlyLower>();
    all.push_back({"mass_matrix", {q}, {"q"}, {sx_of(M)}, {"out"}});
  }
  {
    ADData d(ad);
    all.push_back({"rnea", {q, v, a}, {"q", "v", "a"}, {sx_of(pin::rnea(ad, d, q_, v_, a_))}, {"out"}});
  }
  {
    ADData d(ad);
    all.push_back({"aba", {q, v, tau}, {"q", "v", "tau"}, {sx_of(pin::aba(ad, d, q_, v_, tau_))}, {"out"}});
  }

  std::ofstream ops(dir + "ops.tsv");
  ops << "function\tflops\tflops_cse\n";
  for (const Out& o : all) {
    const casadi::Function raw(o.name + "_raw", o.in, o.out);
    const casadi::Function f(o.name, o.in, SX::cse(o.out), o.in_names, o.out_names);
    casadi::CodeGenerator cg(o.name + ".c", casadi::Dict{{"with_header", true}});
    cg.add(f);
    cg.generate(dir);
    ops << o.name << "\t" << flops(raw) << "\t" << flops(f) << "\n";
    std::printf("%s: %lld flops, %lld after cse\n", o.name.c_str(), (long long)flops(raw), (long long)flops(f));
  }
  return ops ? 0 : 1;
}
