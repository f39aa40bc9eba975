// hdrive analyze: the report's analyses as JSON (controllability of Appendix B, tracking
// dynamics (3.15)).
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "hdrive/cli/arg_parser.h"
#include "hdrive/control/servo_filter.h"
#include "hdrive/control/servo_loop3.h"
#include "hdrive/model/analysis/controllability.h"
#include "hdrive/model/analysis/link_dynamics.h"
#include "hdrive/model/analysis/linearisation.h"
#include "hdrive/params/plant_params.h"
#include "subcommands.h"

namespace hdrive::tool {
namespace {

/// "a,b,c" -> numbers; empty on a malformed list.
std::vector<double> parse_list(const std::string& text) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      out.push_back(std::stod(item, &used));
      if (used != item.size() || !std::isfinite(out.back())) return {};
    } catch (const std::exception&) {
      return {};
    }
  }
  return out;
}

template <typename Matrix>
void print_matrix_json(const Matrix& m) {
  std::printf("[");
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    std::printf(r ? ",\n  [" : "\n  [");
    for (Eigen::Index c = 0; c < m.cols(); ++c) std::printf(c ? ", %.10g" : "%.10g", m(r, c));
    std::printf("]");
  }
  std::printf("\n]");
}

template <int N, int M>
void print_controllability(const Linearisation<N, M>& lin) {
  const auto P = controllability_matrix<N, M>(lin.A, lin.B);
  std::printf("{\"rank\": %d, \"n\": %d, \"matrix\": ", numerical_rank(P), N);
  print_matrix_json(P);
  std::printf("}\n");
}

int controllability(int argc, const char* const* argv) {
  std::string model = "tilt4", at, params;
  cli::ArgParser p("hdrive analyze controllability",
                   "Prints the controllability matrix P = [B, AB, ..., A^(n-1)B] (B.14) of the Jacobian\n"
                   "linearisation at rest (zero velocity and input) and its numerical rank, as JSON.\n"
                   "States are ordered (q, q-dot): tilt4 q = (y, phi, x, theta) as in Appendix B,\n"
                   "rigid3 q = (r_x, r_y, theta).");
  p.choice("model", &model, {"rigid3", "tilt4"}, "model (default tilt4)");
  p.option("at", &at, "Q1,Q2,...", "configuration q (default: tilt4 (0, 0, D, 0) as in B.2, rigid3 (0, 0, 0))");
  p.option("params", &params, "FILE", "parameter file (default: built-in Table B.2 / Table 4.1)");
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;

  const std::vector<double> q = parse_list(at);
  if (model == "tilt4") {
    const Tilt4Params tp = params.empty() ? Tilt4Params{} : load_tilt4_params(params);
    Tilt4State x0 = Tilt4State::Zero();
    x0(2) = tp.D;
    if (!at.empty()) {
      if (q.size() != 4) {
        std::fprintf(stderr, "hdrive analyze controllability: --at needs 4 numbers y,phi,x,theta for tilt4, got '%s'\n", at.c_str());
        return 2;
      }
      for (int i = 0; i < 4; ++i) x0(i) = q[static_cast<std::size_t>(i)];
    }
    print_controllability(tilt4_linearisation(tp, x0, Vec3::Zero()));
  } else {
    const Rigid3Params rp = params.empty() ? Rigid3Params{} : load_rigid3_params(params);
    Rigid3State x0 = Rigid3State::Zero();
    if (!at.empty()) {
      if (q.size() != 3) {
        std::fprintf(stderr, "hdrive analyze controllability: --at needs 3 numbers r_x,r_y,theta for rigid3, got '%s'\n", at.c_str());
        return 2;
      }
      for (int i = 0; i < 3; ++i) x0(i) = q[static_cast<std::size_t>(i)];
    }
    print_controllability(rigid3_linearisation(rp, x0, Vec2::Zero()));
  }
  return 0;
}

int tracking(int argc, const char* const* argv) {
  std::string accel, params;
  cli::ArgParser p("hdrive analyze tracking-dynamics",
                   "Prints the eigenvalues of the tracking dynamics' linearisation (3.15) about theta = 0\n"
                   "for constant output accelerations, and whether they are all in the open left half-plane.");
  p.option("accel", &accel, "AX,AY", "constant (r_x'', r_y'') [m/s^2] (required)");
  p.option("params", &params, "FILE", "rigid3 parameter file (default: built-in Table 4.1)");
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;
  const std::vector<double> a = parse_list(accel);
  if (a.size() != 2) {
    std::fprintf(stderr, "hdrive analyze tracking-dynamics: --accel needs two numbers AX,AY, got '%s'\n", accel.c_str());
    return 2;
  }
  const Rigid3Params rp = params.empty() ? Rigid3Params{} : load_rigid3_params(params);
  const auto ev = eigenvalues2(tracking_linearisation(rp, Vec2{a[0], a[1]}));
  const bool stable = ev(0).real() < 0.0 && ev(1).real() < 0.0;
  std::printf("{\"eigenvalues\": [[%.10g, %.10g], [%.10g, %.10g]], \"stable\": %s}\n", ev(0).real(),
              ev(0).imag(), ev(1).real(), ev(1).imag(), stable ? "true" : "false");
  return 0;
}

int servo_design(int argc, const char* const* argv) {
  double rate = 2000.0, crossover = 30.0, margin = 40.0;
  cli::ArgParser p("hdrive analyze servo-design",
                   "Prints the PI lead/lag design of the X and Y motors (servo_design.h) for the controller's\n"
                   "model (Table 4.1): gain K, lead ratio, and the direct feed-through D = du_k/de_k that bounds\n"
                   "the current step of a live retune, |du| <= |D_new - D_old| |e_k - e_{k-1}| (servo_filter.h).");
  p.option("rate", &rate, "HZ", "loop rate (default 2000)", 1.0, 100000.0);
  p.option("crossover", &crossover, "HZ", "crossover (default 30)", 0.01, 10000.0);
  p.option("margin", &margin, "DEG", "phase margin (default 40)", 1.0, 89.0);
  if (const auto r = p.parse(argc, argv); !r.run) return r.exit_code;
  ServoLoop3Config c = default_servo_loop3_config(Rigid3Params{}, 1.0 / rate);
  std::printf("{");
  const char* sep = "";
  for (auto [name, spec] : {std::pair{"x", c.x}, std::pair{"y", c.y}}) {
    spec.crossover_hz = crossover;
    spec.phase_margin_deg = margin;
    const ServoDesign d = design_servo(spec);
    const ServoFilter f(d, c.current_limit);
    std::printf("%s\"%s\": {\"K\": %.17g, \"lead_ratio\": %.17g, \"direct_gain\": %.17g}", sep, name, d.K, d.lead_ratio,
                f.direct_gain());
    sep = ", ";
  }
  std::printf("}\n");
  return 0;
}

}  // namespace

int analyze(int argc, const char* const* argv) {
  const std::string what = argc > 1 ? argv[1] : "";
  if (what == "controllability") return controllability(argc - 1, argv + 1);
  if (what == "tracking-dynamics") return tracking(argc - 1, argv + 1);
  if (what == "servo-design") return servo_design(argc - 1, argv + 1);
  const bool help = what == "-h" || what == "--help";
  std::fprintf(help ? stdout : stderr,
               "usage: hdrive analyze controllability|tracking-dynamics|servo-design [options]\n"
               "  controllability     rank and matrix of (B.14) at a rest point (JSON)\n"
               "  tracking-dynamics   eigenvalues of (3.15) for constant accelerations (JSON)\n"
               "  servo-design        the servo's PI lead/lag design and direct feed-through (JSON)\n");
  if (!help && !what.empty()) std::fprintf(stderr, "hdrive analyze: unknown analysis '%s'\n", what.c_str());
  return help ? 0 : 2;
}

}  // namespace hdrive::tool
