// Timing / instruction-count harness of Pinocchio's algorithms, the C++ side of
// benches/compare/run.sh; same states, timing method and command line as
// benches/examples/time_ours.rs:
//   pinocchio_bench MODEL.txt time [FUNCTION...] | count FUNCTION N | check | list
// The templates are instantiated here, from the `pin` wheel's headers, without
// PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION, and nothing of the wheel is linked: the model comes from
// dump_model.py (plain numbers) and is rebuilt with addJoint / appendBodyToJoint.
// Instantiating the templates takes g++ about 3 minutes (mostly front end) and 4 GB: the Makefile
// builds it once per variant (native, x86-64-v3) and reuses it. (Split into translation units, it
// costs more CPU time in all: each one instantiates much of the joint machinery again.)
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/center-of-mass.hpp>
#include <pinocchio/algorithm/centroidal.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>

#define PROGRAM_NAME "pinocchio_bench"
#include "bench_common.h"
#include "pinocchio_model.hpp"

namespace pin = pinocchio;

struct Bench {
  const pin::Model& model;
  pin::Data data;
  std::vector<Eigen::VectorXd> q, v, a;
  double sink = 0;
  Bench(const pin::Model& m, const bench_state* st) : model(m), data(m) {
    for (int k = 0; k < BENCH_NSTATES; ++k) {
      q.push_back(Eigen::Map<const Eigen::VectorXd>(st[k].q, m.nq));
      v.push_back(Eigen::Map<const Eigen::VectorXd>(st[k].v, m.nv));
      a.push_back(Eigen::Map<const Eigen::VectorXd>(st[k].a, m.nv));
    }
  }
};

// One call of each algorithm on state i; returns one output element (for the sink).
#define ALGO(NAME, BODY)                                                  \
  struct NAME##_t {                                                       \
    static inline double call(Bench& b, long i) {                         \
      const pin::Model& model = b.model;                                  \
      pin::Data& data = b.data;                                           \
      const Eigen::VectorXd& q = b.q[i & (BENCH_NSTATES - 1)];            \
      const Eigen::VectorXd& v = b.v[i & (BENCH_NSTATES - 1)];            \
      const Eigen::VectorXd& a = b.a[i & (BENCH_NSTATES - 1)];            \
      (void)v;                                                            \
      (void)a;                                                            \
      BODY                                                                \
    }                                                                     \
  };

template <class A>
static double loop(void* p, long k) {
  Bench& b = *static_cast<Bench*>(p);
  double acc = 0, t0 = bench_now_ns();
  for (long i = 0; i < k; ++i) acc += A::call(b, i);
  double dt = bench_now_ns() - t0;
  b.sink += acc;
  return dt;
}

template <class A>
static void count(Bench& b, long n) {
  for (long i = 0; i < n; ++i) b.sink += A::call(b, i);
}

struct Entry {
  const char* name;
  bench_loop_fn loop;
  void (*count)(Bench&, long);
  double (*call)(Bench&, long);
};
#define E(NAME) {#NAME, loop<NAME##_t>, count<NAME##_t>, NAME##_t::call}
ALGO(computeCentroidalMap, { return pin::computeCentroidalMap(model, data, q)(3, 7); })
ALGO(ccrba, { return pin::ccrba(model, data, q, v)(3, 7); })
ALGO(dccrba, {
  pin::dccrba(model, data, q, v);
  return data.dAg(3, 7) + data.Ag(3, 7);
})
ALGO(computeCentroidalMomentum, { return pin::computeCentroidalMomentum(model, data, q, v).angular()[1]; })
ALGO(centerOfMass, { return pin::centerOfMass(model, data, q, false)[2]; })
ALGO(crba, { return pin::crba(model, data, q)(7, 7); })
ALGO(rnea, { return pin::rnea(model, data, q, v, a)[7]; })
ALGO(aba, { return pin::aba(model, data, q, v, a)[7]; })
static const Entry ENTRIES[] = {
    E(computeCentroidalMap), E(ccrba), E(dccrba), E(computeCentroidalMomentum),
    E(centerOfMass), E(crba), E(rnea), E(aba),
};

static std::vector<const Entry*> entries() {
  std::vector<const Entry*> all;
  for (const Entry& e : ENTRIES) all.push_back(&e);
  return all;
}

static const Entry& find(const char* name) {
  for (const Entry* e : entries())
    if (!std::strcmp(e->name, name)) return *e;
  fail(std::string("unknown function ") + name);
  std::abort();
}

template <class M>
static void print_rowmajor(const M& m, bool& first) {
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      std::printf("%s%.17g", first ? "" : ",", double(m(r, c)));
      first = false;
    }
}

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: pinocchio_bench MODEL.txt time [FUNCTION...] | count FUNCTION N | check | list\n");
    return 2;
  }
  const pin::Model model = load_model(argv[1]);
  static bench_state st[BENCH_NSTATES];
  bench_states(st, model.nq, model.nv);
  Bench b(model, st);
  const std::string mode = argv[2];
  if (mode == "time") {
    std::printf("{");
    const std::vector<const Entry*> all = entries();
    int n = argc > 3 ? argc - 3 : int(all.size());
    for (int i = 0; i < n; ++i) {
      const Entry& e = argc > 3 ? find(argv[3 + i]) : *all[i];
      double ns = bench_time(e.loop, &b);
      std::printf("%s\"%s\": %.2f", i ? ", " : "", e.name, ns);
    }
    std::printf("}\n");
    std::fprintf(stderr, "sink %g\n", b.sink);
  } else if (mode == "count" && argc == 5) {
    find(argv[3]).count(b, std::atol(argv[4]));
    std::printf("%g\n", b.sink);
  } else if (mode == "check") {
    // outputs at state 0, row-major; dccrba gives [Ag; dAg];
    // crba's strict lower triangle (not computed by Pinocchio) is filled from the upper one.
    pin::Data& d = b.data;
    std::printf("{");
    const std::vector<const Entry*> all = entries();
    for (size_t i = 0; i < all.size(); ++i) {
      const Entry& e = *all[i];
      e.call(b, 0);
      std::printf("%s\"%s\": [", i ? ", " : "", e.name);
      bool first = true;
      const std::string n = e.name;
      if (n == "computeCentroidalMap" || n == "ccrba") print_rowmajor(d.Ag, first);
      else if (n == "dccrba") {
        print_rowmajor(d.Ag, first);
        print_rowmajor(d.dAg, first);
      } else if (n == "computeCentroidalMomentum") print_rowmajor(d.hg.toVector(), first);
      else if (n == "centerOfMass") print_rowmajor(d.com[0], first);
      else if (n == "crba") {
        Eigen::MatrixXd M = d.M;
        M.triangularView<Eigen::StrictlyLower>() = M.transpose().triangularView<Eigen::StrictlyLower>();
        print_rowmajor(M, first);
      } else if (n == "rnea") print_rowmajor(d.tau, first);
      else print_rowmajor(d.ddq, first);
      std::printf("]");
    }
    std::printf("}\n");
  } else if (mode == "list") {
    for (const Entry* e : entries()) std::puts(e->name);
  } else {
    fail("bad arguments");
  }
  return 0;
}
