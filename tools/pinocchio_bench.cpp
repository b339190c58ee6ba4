// Times Pinocchio's dynamics algorithms on one robot: the quantities a trajectory-tracking
// controller needs. Built and run by tools/pinocchio_bench.py (see its docstring for the flags);
// not part of the test suite.
//
//   pinocchio_bench URDF TIP [--states N] [--repeats R] [--passes P] [--seed S]
//
// The model is Pinocchio's model of URDF (fixed base), reduced to the chain from the root to the
// frame TIP: every joint off that chain is locked at q = 0 with buildReducedModel, exactly as
// tools/pinocchio_fixtures.py does in Python. N random states (seeded; q uniform within the
// position limits, v and a uniform in [-2, 2]) are cycled through; each timed batch makes P * N
// calls of one algorithm, the batches of the different algorithms are interleaved, and the median
// over R batches is reported in ns per call. Output: key=value lines on stdout.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "pinocchio/algorithm/aba.hpp"
#include "pinocchio/algorithm/crba.hpp"
#include "pinocchio/algorithm/joint-configuration.hpp"
#include "pinocchio/algorithm/model.hpp"
#include "pinocchio/algorithm/rnea-derivatives.hpp"
#include "pinocchio/algorithm/rnea.hpp"
#include "pinocchio/multibody.hpp"
#include "pinocchio/parsers/urdf.hpp"

namespace
{
  using Clock = std::chrono::steady_clock;
  using pinocchio::Data;
  using pinocchio::Model;
  using Eigen::VectorXd;

  volatile double g_sink = 0.0;

  struct State
  {
    VectorXd q, v, a;
  };

  double median(std::vector<double> x)
  {
    std::sort(x.begin(), x.end());
    const std::size_t n = x.size();
    return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
  }

  [[noreturn]] void usage(const char * msg)
  {
    std::cerr << "pinocchio_bench: " << msg << "\n"
              << "usage: pinocchio_bench URDF TIP [--states N] [--repeats R] [--passes P] "
                 "[--seed S]\n";
    std::exit(2);
  }

  std::string join_vector(const VectorXd & x)
  {
    std::ostringstream s;
    s.precision(17);
    for (Eigen::Index i = 0; i < x.size(); ++i)
      s << (i ? "," : "") << x[i];
    return s.str();
  }

  std::string join_matrix(const Eigen::MatrixXd & m)
  {
    std::ostringstream s;
    s.precision(17);
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      for (Eigen::Index j = 0; j < m.cols(); ++j)
        s << (i || j ? "," : "") << m(i, j);
    return s.str();
  }
} // namespace

int main(int argc, char ** argv)
{
  if (argc < 3)
    usage("need URDF and TIP");
  const std::string urdf = argv[1];
  const std::string tip = argv[2];
  long n_states = 1000, repeats = 11, passes = 2;
  unsigned long long seed = 20261216ULL;
  for (int i = 3; i < argc; ++i)
  {
    const std::string opt = argv[i];
    if (i + 1 >= argc)
      usage(("missing value for " + opt).c_str());
    const char * val = argv[++i];
    if (opt == "--states")
      n_states = std::atol(val);
    else if (opt == "--repeats")
      repeats = std::atol(val);
    else if (opt == "--passes")
      passes = std::atol(val);
    else if (opt == "--seed")
      seed = std::strtoull(val, nullptr, 10);
    else
      usage(("unknown option " + opt).c_str());
  }
  if (n_states < 1 || repeats < 1 || passes < 1)
    usage("--states, --repeats and --passes must be >= 1");

  // --- the model: root -> tip chain, every other joint locked at q = 0 ---
  Model full;
  pinocchio::urdf::buildModel(urdf, full);
  if (!full.existFrame(tip))
    usage(("no frame named " + tip + " in " + urdf).c_str());
  const auto tip_full = full.getFrameId(tip);
  const auto & chain_vec = full.supports[full.frames[tip_full].parentJoint];
  const std::set<pinocchio::JointIndex> chain(chain_vec.begin(), chain_vec.end());
  std::vector<pinocchio::JointIndex> locked;
  for (pinocchio::JointIndex j = 1; j < (pinocchio::JointIndex)full.njoints; ++j)
    if (!chain.count(j))
      locked.push_back(j);
  // pinocchio::neutral is q = 0 for revolute and prismatic joints (the only ones the shipped
  // robots have), as in tools/pinocchio_fixtures.py.
  const VectorXd q_ref = pinocchio::neutral(full);
  Model model;
  pinocchio::buildReducedModel(full, locked, q_ref, model);
  Data data(model);
  const int nv = model.nv;

  // --- random states ---
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0), sym(-2.0, 2.0);
  std::vector<State> states((std::size_t)n_states);
  for (auto & s : states)
  {
    s.q.resize(model.nq);
    s.v.resize(nv);
    s.a.resize(nv);
    for (int i = 0; i < model.nq; ++i)
    {
      const double lo = model.lowerPositionLimit[i], hi = model.upperPositionLimit[i];
      s.q[i] = lo + (hi - lo) * unit(rng);
    }
    for (int i = 0; i < nv; ++i)
      s.v[i] = sym(rng);
    for (int i = 0; i < nv; ++i)
      s.a[i] = sym(rng);
  }

  // --- the timed calls; each consumes part of its result so nothing is dead code ---
  struct Bench
  {
    const char * key;
    std::function<double(const State &)> call;
    std::vector<double> ns;
  };
  std::vector<Bench> benches;
  benches.push_back({"rnea_derivatives", [&](const State & s) {
                       pinocchio::computeRNEADerivatives(model, data, s.q, s.v, s.a);
                       return data.dtau_dq(nv - 1, 0) + data.dtau_dv(0, nv - 1) + data.M(0, nv - 1);
                     }});
  benches.push_back({"crba", [&](const State & s) {
                       // Pinocchio 4: crba(model, data, q, convention = Convention::LOCAL). q as
                       // a Ref, the type of the wheel's instantiation (used with --library).
                       const Eigen::Ref<const VectorXd> q(s.q);
                       const auto & m = pinocchio::crba(model, data, q, pinocchio::Convention::LOCAL);
                       return m(0, nv - 1) + m(nv - 1, nv - 1);
                     }});
  benches.push_back({"minverse", [&](const State & s) {
                       const auto & mi = pinocchio::computeMinverse(model, data, s.q);
                       return mi(0, nv - 1) + mi(0, 0);
                     }});
  benches.push_back({"coriolis", [&](const State & s) {
                       const auto & c = pinocchio::computeCoriolisMatrix(model, data, s.q, s.v);
                       return c(nv - 1, 0) + c(0, nv - 1);
                     }});
  // The controller's sequence, back to back on one state (1 + 3 + 4 of the list above).
  benches.push_back({"sequence", [&](const State & s) {
                       pinocchio::computeRNEADerivatives(model, data, s.q, s.v, s.a);
                       double acc = data.dtau_dq(nv - 1, 0) + data.dtau_dv(0, nv - 1);
                       acc += pinocchio::computeMinverse(model, data, s.q)(0, nv - 1);
                       acc += pinocchio::computeCoriolisMatrix(model, data, s.q, s.v)(nv - 1, 0);
                       return acc;
                     }});

  const std::size_t batch = (std::size_t)(passes * n_states);
  auto run_batch = [&](Bench & b) {
    double acc = 0.0;
    const auto t0 = Clock::now();
    for (std::size_t k = 0; k < batch; ++k)
      acc += b.call(states[k % states.size()]);
    const auto t1 = Clock::now();
    g_sink = g_sink + acc;
    return std::chrono::duration<double, std::nano>(t1 - t0).count() / (double)batch;
  };
  for (auto & b : benches) // warm-up
    run_batch(b);
  for (long r = 0; r < repeats; ++r)
    for (auto & b : benches)
      b.ns.push_back(run_batch(b));

  // --- a check the driver compares with Pinocchio's Python bindings ---
  const State & s0 = states[0];
  Data check(model);
  Eigen::MatrixXd m0 = pinocchio::crba(model, check, s0.q);
  m0.triangularView<Eigen::StrictlyLower>() = m0.transpose().triangularView<Eigen::StrictlyLower>();
  pinocchio::computeRNEADerivatives(model, check, s0.q, s0.v, s0.a);

  std::printf("pinocchio_version=%s\n", PINOCCHIO_VERSION);
  std::printf("eigen_version=%d.%d.%d\n", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION);
  std::printf("eigen_simd=%s\n", Eigen::SimdInstructionSetsInUse());
  std::printf("eigen_max_align_bytes=%d\n", (int)EIGEN_MAX_ALIGN_BYTES);
#ifdef PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION
  std::printf("algorithms=library\n");
#else
  std::printf("algorithms=header\n");
#endif
  std::printf("nq=%d\nnv=%d\n", model.nq, nv);
  {
    std::string names;
    for (auto j : locked)
      names += (names.empty() ? "" : ",") + full.names[j];
    std::printf("locked=%s\n", names.c_str());
  }
  std::printf("states=%ld\nrepeats=%ld\ncalls_per_batch=%zu\n", n_states, repeats, batch);
  for (const auto & b : benches)
  {
    std::printf("%s_ns=%.1f\n", b.key, median(b.ns));
    std::printf("%s_min_ns=%.1f\n", b.key, *std::min_element(b.ns.begin(), b.ns.end()));
  }
  std::printf("check_q=%s\n", join_vector(s0.q).c_str());
  std::printf("check_v=%s\n", join_vector(s0.v).c_str());
  std::printf("check_a=%s\n", join_vector(s0.a).c_str());
  std::printf("check_M=%s\n", join_matrix(m0).c_str());
  std::printf("check_dtau_dq=%s\n", join_matrix(check.dtau_dq).c_str());
  std::printf("sink=%g\n", (double)g_sink);
  return 0;
}
