// Times Pinocchio's C++ dynamics on the committed robots, the peer of issue 14's generated code.
//
// Built and run by benches/pinocchio/run.sh against the headers and libraries of the `pin` wheel. For each URDF
// given on the command line it loads the model (fixed base), draws STATES seeded random states (q within the joint
// limits, v and tau uniform), checks that RNEA gives back tau from ABA's answer, and times aba, crba, rnea,
// computeCoriolisMatrix and computeGeneralizedGravity: REPEATS repeats of a loop over the states, each about 10 ms
// long so that the clock's cost vanishes, reporting the median and the fastest repeat in nanoseconds per call.
// Then ABA and RNEA on planar n-link chains built in code (revolute joints about z, a point mass at each link's
// end), the workload of benches/chain.rs.

#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/constrained-dynamics.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

namespace {

using pinocchio::Data;
using pinocchio::Model;
using Vector = Eigen::VectorXd;

constexpr int STATES = 64;
constexpr int REPEATS = 31;
constexpr double TARGET_SECONDS = 0.01;

// Keeps every result alive so that the compiler cannot drop a timed call.
volatile double sink = 0.0;

struct State {
  Vector q, v, tau;
};

// Seeded states: each coordinate within its limits (cut to one turn around the middle where the limits are wider),
// a continuous joint's (cos, sin) from a uniform angle, v in [-1, 1] rad/s and tau in [-5, 5] N m.
std::vector<State> draw_states(const Model& model, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<State> states;
  for (int s = 0; s < STATES; ++s) {
    State state{Vector::Zero(model.nq), Vector::Zero(model.nv), Vector::Zero(model.nv)};
    for (pinocchio::JointIndex j = 1; j < static_cast<pinocchio::JointIndex>(model.njoints); ++j) {
      const int iq = model.joints[j].idx_q();
      if (model.joints[j].nq() == 7) {
        // A free flyer: a position in [-1, 1]^3 and a uniform unit quaternion.
        std::normal_distribution<double> normal;
        Eigen::Vector4d quat(normal(rng), normal(rng), normal(rng), normal(rng));
        quat.normalize();
        for (int k = 0; k < 3; ++k) state.q[iq + k] = -1.0 + 2.0 * unit(rng);
        for (int k = 0; k < 4; ++k) state.q[iq + 3 + k] = quat[k];
      } else if (model.joints[j].nq() == 2) {
        const double angle = -M_PI + 2.0 * M_PI * unit(rng);
        state.q[iq] = std::cos(angle);
        state.q[iq + 1] = std::sin(angle);
      } else {
        const double lower = model.lowerPositionLimit[iq], upper = model.upperPositionLimit[iq];
        const double mid = 0.5 * (lower + upper);
        const double lo = std::max(lower, mid - M_PI), hi = std::min(upper, mid + M_PI);
        state.q[iq] = lo + (hi - lo) * unit(rng);
      }
    }
    for (int i = 0; i < model.nv; ++i) {
      state.v[i] = -1.0 + 2.0 * unit(rng);
      state.tau[i] = -5.0 + 10.0 * unit(rng);
    }
    states.push_back(state);
  }
  return states;
}

// Nanoseconds per call over REPEATS repeats: the median, and the fastest repeat (the least disturbed by other
// processes on a shared machine).
struct Timing {
  double median, min;
};

// Times `call` over all states. A template, not std::function, so that no indirect call is timed with it.
template <class Call>
Timing time_ns(const std::vector<State>& states, const Call& call) {
  using clock = std::chrono::steady_clock;
  // Calibrate: how many passes over the states fill TARGET_SECONDS.
  long passes = 1;
  for (;;) {
    const auto start = clock::now();
    for (long p = 0; p < passes; ++p)
      for (const State& s : states) sink = sink + call(s);
    const double seconds = std::chrono::duration<double>(clock::now() - start).count();
    if (seconds >= TARGET_SECONDS / 4) {
      passes = std::max(1L, static_cast<long>(passes * TARGET_SECONDS / seconds));
      break;
    }
    passes *= 4;
  }
  std::vector<double> per_call;
  for (int r = 0; r < REPEATS; ++r) {
    const auto start = clock::now();
    for (long p = 0; p < passes; ++p)
      for (const State& s : states) sink = sink + call(s);
    const double ns = std::chrono::duration<double, std::nano>(clock::now() - start).count();
    per_call.push_back(ns / (static_cast<double>(passes) * states.size()));
  }
  std::sort(per_call.begin(), per_call.end());
  return {per_call[REPEATS / 2], per_call.front()};
}

struct Row {
  std::string what;
  Timing ns;
};

// Every timed function of one model, in the table's order; with `feet`, also the contact dynamics of those frames
// as 3D point contacts (constraintDynamics, LOCAL_WORLD_ALIGNED, proximal settings that solve the KKT system once).
std::vector<Row> time_model(const Model& model, unsigned seed, const std::vector<std::string>& feet) {
  Data data(model);
  const std::vector<State> states = draw_states(model, seed);
  using pinocchio::Convention;
  // The timed calls compute what they should: RNEA of ABA's answer gives back tau.
  double worst = 0.0;
  for (const State& s : states) {
    const Vector qdd = pinocchio::aba(model, data, s.q, s.v, s.tau, Convention::LOCAL);
    const Vector back = pinocchio::rnea(model, data, s.q, s.v, qdd);
    worst = std::max(worst, (back - s.tau).lpNorm<Eigen::Infinity>() / s.tau.lpNorm<Eigen::Infinity>());
  }
  if (worst > 1e-10) {
    std::fprintf(stderr, "RNEA(ABA(tau)) differs from tau by %g relative\n", worst);
    std::exit(1);
  }
  std::vector<Row> rows;
  rows.push_back({"aba", time_ns(states, [&](const State& s) {
                    return pinocchio::aba(model, data, s.q, s.v, s.tau, Convention::LOCAL)[0];
                  })});
  rows.push_back({"aba_world", time_ns(states, [&](const State& s) {
                    return pinocchio::aba(model, data, s.q, s.v, s.tau, Convention::WORLD)[0];
                  })});
  rows.push_back({"crba", time_ns(states, [&](const State& s) {
                    return pinocchio::crba(model, data, s.q, Convention::LOCAL)(0, 0);
                  })});
  rows.push_back({"crba_world", time_ns(states, [&](const State& s) {
                    return pinocchio::crba(model, data, s.q, Convention::WORLD)(0, 0);
                  })});
  // RNEA at the state's tau taken as an acceleration: the same work as at any other.
  rows.push_back({"rnea", time_ns(states, [&](const State& s) {
                    return pinocchio::rnea(model, data, s.q, s.v, s.tau)[0];
                  })});
  rows.push_back({"coriolis", time_ns(states, [&](const State& s) {
                    return pinocchio::computeCoriolisMatrix(model, data, s.q, s.v)(0, 0);
                  })});
  rows.push_back({"gravity", time_ns(states, [&](const State& s) {
                    return pinocchio::computeGeneralizedGravity(model, data, s.q)[0];
                  })});
  if (!feet.empty()) {
    pinocchio::RigidConstraintModelVector contacts;
    pinocchio::RigidConstraintDataVector contact_data;
    for (const std::string& foot : feet) {
      const pinocchio::Frame& frame = model.frames[model.getFrameId(foot)];
      contacts.push_back(pinocchio::RigidConstraintModel(pinocchio::CONTACT_3D, model, frame.parentJoint,
                                                         frame.placement, pinocchio::LOCAL_WORLD_ALIGNED));
      contact_data.push_back(pinocchio::RigidConstraintData(contacts.back()));
    }
    pinocchio::initConstraintDynamics(model, data, contacts, contact_data);
    pinocchio::ProximalSettings settings(1e-12, 0.0, 1);
    rows.push_back({"contact", time_ns(states, [&](const State& s) {
                      return pinocchio::constraintDynamics(model, data, s.q, s.v, s.tau, contacts, contact_data,
                                                           settings)[0];
                    })});
  }
  // The analytic derivatives of issue 23, filling data.dtau_dq, dtau_dv, M and data.ddq_dq, ddq_dv, Minv.
  rows.push_back({"d_rnea", time_ns(states, [&](const State& s) {
                    pinocchio::computeRNEADerivatives(model, data, s.q, s.v, s.tau);
                    return data.dtau_dq(0, 0);
                  })});
  rows.push_back({"d_aba", time_ns(states, [&](const State& s) {
                    pinocchio::computeABADerivatives(model, data, s.q, s.v, s.tau);
                    return data.ddq_dq(0, 0);
                  })});
  return rows;
}

// A planar chain of n links of length 1 m, revolute about z, a 1 kg point mass at each link's end.
Model planar_chain(int n) {
  Model model;
  pinocchio::JointIndex parent = 0;
  for (int i = 0; i < n; ++i) {
    const pinocchio::SE3 placement(Eigen::Matrix3d::Identity(), Eigen::Vector3d(i == 0 ? 0.0 : 1.0, 0.0, 0.0));
    const std::string name = "joint" + std::to_string(i + 1);
    parent = model.addJoint(parent, pinocchio::JointModelRZ(), placement, name);
    model.appendBodyToJoint(parent, pinocchio::Inertia(1.0, Eigen::Vector3d(1.0, 0.0, 0.0), Eigen::Matrix3d::Zero()));
  }
  // Gravity along −y, in the plane of the motion.
  model.gravity.linear(Eigen::Vector3d(0.0, -9.81, 0.0));
  model.lowerPositionLimit.setConstant(-M_PI);
  model.upperPositionLimit.setConstant(M_PI);
  return model;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s NAME=FILE.urdf ... [--chain N_MAX]\n", argv[0]);
    return 2;
  }
  int chain_max = 0;
  std::printf("%-10s %3s %-11s %10s %10s\n", "robot", "nv", "function", "median ns", "min ns");
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--chain" && i + 1 < argc) {
      chain_max = std::stoi(argv[++i]);
      continue;
    }
    const auto eq = arg.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "expected NAME=FILE.urdf, got `%s`\n", arg.c_str());
      return 2;
    }
    // NAME+ff=FILE:FOOT,FOOT,... loads the robot on a free flyer and times its contact dynamics at the feet.
    std::string name = arg.substr(0, eq), file = arg.substr(eq + 1);
    std::vector<std::string> feet;
    const auto colon = file.find(':');
    if (colon != std::string::npos) {
      std::string list = file.substr(colon + 1);
      file = file.substr(0, colon);
      for (std::size_t at = 0; at <= list.size();) {
        const std::size_t comma = std::min(list.find(',', at), list.size());
        feet.push_back(list.substr(at, comma - at));
        at = comma + 1;
      }
    }
    Model model;
    const bool floating = name.size() > 3 && name.substr(name.size() - 3) == "+ff";
    if (floating) {
      name = name.substr(0, name.size() - 3);
      pinocchio::urdf::buildModel(file, pinocchio::JointModelFreeFlyer(), model);
    } else {
      pinocchio::urdf::buildModel(file, model);
    }
    for (const Row& row : time_model(model, 14u + i, feet))
      std::printf("%-10s %3d %-11s %10.1f %10.1f\n", name.c_str(), model.nv, row.what.c_str(), row.ns.median,
                  row.ns.min);
  }
  for (int n = 1; n <= chain_max; ++n) {
    const Model model = planar_chain(n);
    Data data(model);
    const std::vector<State> states = draw_states(model, 100u + n);
    const Timing aba = time_ns(states, [&](const State& s) {
      return pinocchio::aba(model, data, s.q, s.v, s.tau, pinocchio::Convention::LOCAL)[0];
    });
    const Timing rnea =
        time_ns(states, [&](const State& s) { return pinocchio::rnea(model, data, s.q, s.v, s.tau)[0]; });
    const std::string name = "chain" + std::to_string(n);
    std::printf("%-10s %3d %-11s %10.1f %10.1f\n", name.c_str(), n, "aba", aba.median, aba.min);
    std::printf("%-10s %3d %-11s %10.1f %10.1f\n", name.c_str(), n, "rnea", rnea.median, rnea.min);
  }
  // Printed so that the sink is observable; its value means nothing.
  std::fprintf(stderr, "checksum %g\n", static_cast<double>(sink));
  return 0;
}
