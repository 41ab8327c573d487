// A hand-written C++17 peer of samara's 20-s baseline (issue #15): the thesis formulation's
// right-hand side (12 states, mass at rest, still air, 20 blade-element nodes) integrated by
// Boost.Odeint's runge_kutta_fehlberg78 in a controlled stepper (a hand loop of try_step that
// reuses the derivative after a rejected step). Plain C++, no intrinsics: g++ -O3
// -march=native -fno-math-errno vectorises the node loop. Sines and cosines come from libm;
// -DPEER_FAST_TRIG swaps in a vectorisable port of samara's trig.rs (see README.md).
//
//   peer rhs            reads lines "y[12] dy[12]" (samara's derivatives) from stdin and
//                       prints the largest relative difference of its own derivatives
//   peer endpoint TOL   the state at 20 s (eps_abs = eps_rel = TOL)
//   peer sweep TRUTH K TOL...
//                       per TOL: K flights,
//                       "sweep peer-rkf78 TOL WALL_S CPU_S STEPS EVALS ERROR" (median wall
//                       and thread CPU times) with the error norm of samara's
//                       examples/peer_compare.rs
//
// State: x y z vx vy vz theta phi psi theta_dot phi_dot psi_dot (SI, radians), as samara's
// thesis formulation.

#include <boost/numeric/odeint.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <time.h>

#include "baseline_data.hpp"

namespace odeint = boost::numeric::odeint;
using State = std::array<double, 12>;
using baseline::NODES;

static_assert(NODES % 4 == 0, "the node loop sums in 4 lanes");

namespace {

// Constants of the baseline (mass at rest at s = 0: the mass properties do not change, and
// dI/dt = 0, d(rho_x)/dt = 0), folded once.
struct Model {
  double r[NODES];
  double qw[NODES];  // rho 0.5 w dr: dynamic pressure per u^2 (eq 3-22)
  double cd0, inv_m, g;
  double kx, ky, kz;        // D-45..D-47 inertia combinations
  double inv_ixx, inv_a, inv_b;

  Model() {
    using namespace baseline;
    for (int i = 0; i < NODES; ++i) {
      r[i] = R[i];
      qw[i] = DENSITY * HALF_WEIGHT[i];
    }
    cd0 = CD0;
    inv_m = 1.0 / MASS;
    g = GRAVITY;
    const double m_rho2 = MASS * RHO_X * RHO_X;
    kx = IZZ - IYY;
    ky = IXX - IZZ - m_rho2;
    kz = IYY - IXX + m_rho2;
    inv_ixx = 1.0 / IXX;
    inv_a = 1.0 / (IYY + m_rho2);
    inv_b = 1.0 / (IZZ + m_rho2);
  }
};

const Model MODEL;
unsigned long long g_evals = 0;

#ifdef PEER_FAST_TRIG
// sin and cos of four angles without a library call (built with -DPEER_FAST_TRIG): Cody-Waite
// reduction by pi/2 in three parts and the fdlibm kernels, as samara's trig.rs, in loops
// that g++ vectorises. For |x| <= 1e6 (the flight's angles stay below 2e3 rad).
inline void sin_cos4(const double x[4], double sn[4], double cs[4]) {
  constexpr double TWO_OVER_PI = 0.6366197723675814, ROUNDER = 6755399441055744.0;
  constexpr double P1 = 1.5707963267341256, P2 = 6.077100506303966e-11,
                   P3 = 2.0222662487959506e-21;
  constexpr double S1 = -0.16666666666666632, S2 = 0.00833333333332249,
                   S3 = -0.0001984126982985795, S4 = 2.7557313707070068e-06,
                   S5 = -2.5050760253406863e-08, S6 = 1.58969099521155e-10;
  constexpr double C1 = 0.0416666666666666, C2 = -0.001388888888887411,
                   C3 = 2.480158728947673e-05, C4 = -2.7557314351390663e-07,
                   C5 = 2.087572321298175e-09, C6 = -1.1359647557788195e-11;
  for (int i = 0; i < 4; ++i) {
    const double shifted = x[i] * TWO_OVER_PI + ROUNDER;
    const double k = shifted - ROUNDER;
    const double r = ((x[i] - k * P1) - k * P2) - k * P3;
    const double z = r * r;
    const double s = r + z * r * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
    const double hz = 0.5 * z, w = 1.0 - hz;
    const double c =
        w + (((1.0 - w) - hz) + z * (z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))))));
    std::uint64_t q, sb, cb;
    std::memcpy(&q, &shifted, 8);
    std::memcpy(&sb, &s, 8);
    std::memcpy(&cb, &c, 8);
    q &= 3;
    const std::uint64_t swap = 0 - (q & 1);
    const std::uint64_t sv = ((cb & swap) | (sb & ~swap)) ^ ((q & 2) << 62);
    const std::uint64_t cv = ((sb & swap) | (cb & ~swap)) ^ (((q + 1) & 2) << 62);
    std::memcpy(&sn[i], &sv, 8);
    std::memcpy(&cs[i], &cv, 8);
  }
}
#endif

// The right-hand side.
inline void derivative(const State& y, State& dy) {
  const Model& m = MODEL;
  ++g_evals;
#ifdef PEER_FAST_TRIG
  const double ang[4] = {y[6], y[7], y[8], 0.0};
  double sn[4], cn[4];
  sin_cos4(ang, sn, cn);
  const double st = sn[0], ct = cn[0], sp = sn[1], cp = cn[1], ss = sn[2], cs = cn[2];
#else
  const double st = std::sin(y[6]), ct = std::cos(y[6]);
  const double sp = std::sin(y[7]), cp = std::cos(y[7]);
  const double ss = std::sin(y[8]), cs = std::cos(y[8]);
#endif
  const double td = y[9], pd = y[10], sd = y[11];
  // eq A-7: inertial to body, rows 2 and 3 (row 1, the span, carries no load)
  const double r10 = -sp * cs - cp * st * ss, r11 = cp * cs - sp * st * ss, r12 = ct * ss;
  const double r20 = sp * ss - cp * st * cs, r21 = -cp * ss - sp * st * cs, r22 = ct * cs;
  // eq B-9: body rates
  const double wx = sd + pd * st;
  const double wy = pd * ct * ss - td * cs;
  const double wz = pd * ct * cs + td * ss;
  // eq 3-6 (still air): body velocity of Q; v_xb is not needed (F_x = 0)
  const double vy = r10 * y[3] + r11 * y[4] + r12 * y[5];
  const double vz = r20 * y[3] + r21 * y[4] + r22 * y[5];

  // Blade elements, eqs 3-11 to 3-26: per-node loads, then sums in 4 lanes.
  double dfy[NODES], dfz[NODES];
  for (int i = 0; i < NODES; ++i) {
    const double l = m.r[i];
    const double vpy = vy + wz * l;  // eq 3-11
    const double vpz = vz - wy * l;
    const double u2 = vpy * vpy + vpz * vpz;  // eq 3-15
    const double inv_u = 1.0 / std::sqrt(u2 + 2.2250738585072014e-308);
    const double sa = -vpz * inv_u;  // alpha = atan2(-v_Pz, v_Py), eq 3-18
    const double ca = vpy * inv_u;
    const double cl = 6.283185307179586 * sa;  // eq 3-20
    const double cd = cl * sa + m.cd0;
    const double q = m.qw[i] * u2;  // eq 3-22
    dfy[i] = q * (sa * cl - ca * cd);
    dfz[i] = q * (ca * cl + sa * cd);
  }
  double fy4[4] = {0, 0, 0, 0}, fz4[4] = {0, 0, 0, 0}, my4[4] = {0, 0, 0, 0},
         mz4[4] = {0, 0, 0, 0};
  for (int i = 0; i < NODES; i += 4) {
    for (int k = 0; k < 4; ++k) {
      fy4[k] += dfy[i + k];  // eq 3-23
      fz4[k] += dfz[i + k];
      my4[k] -= m.r[i + k] * dfz[i + k];  // eq 3-26
      mz4[k] += m.r[i + k] * dfy[i + k];
    }
  }
  const double fy = (fy4[0] + fy4[1]) + (fy4[2] + fy4[3]);
  const double fz = (fz4[0] + fz4[1]) + (fz4[2] + fz4[3]);
  const double my = (my4[0] + my4[1]) + (my4[2] + my4[3]);
  const double mz = (mz4[0] + mz4[1]) + (mz4[2] + mz4[3]);

  // D-45..D-47 with M_x = 0 and constant mass properties
  const double wx_dot = -m.kx * wy * wz * m.inv_ixx;
  const double wy_dot = (my - m.ky * wx * wz) * m.inv_a;
  const double wz_dot = (mz - m.kz * wx * wy) * m.inv_b;
  // B-10 inverted
  const double a_y = wy_dot + pd * td * st * ss - pd * sd * ct * cs - td * sd * ss;
  const double a_z = wz_dot + pd * td * st * cs + pd * sd * ct * ss - td * sd * cs;
  const double phi_dd = (a_y * ss + a_z * cs) / ct;
  const double theta_dd = a_z * ss - a_y * cs;
  const double psi_dd = wx_dot - phi_dd * st - pd * td * ct;
  // E-3..E-5 with F_xb = 0: v' = R^T F_b / m - g e_z
  dy[0] = y[3];
  dy[1] = y[4];
  dy[2] = y[5];
  dy[3] = (r10 * fy + r20 * fz) * m.inv_m;
  dy[4] = (r11 * fy + r21 * fz) * m.inv_m;
  dy[5] = (r12 * fy + r22 * fz) * m.inv_m - m.g;
  dy[6] = td;
  dy[7] = pd;
  dy[8] = sd;
  dy[9] = theta_dd;
  dy[10] = phi_dd;
  dy[11] = psi_dd;
}

struct System {
  void operator()(const State& y, State& dy, double /*t*/) const { derivative(y, dy); }
};

struct Flight {
  State y;
  unsigned long long steps, rejects, evals;
};

// One 20-s flight with eps_abs = eps_rel = tol.
Flight fly(double tol) {
  using Stepper = odeint::runge_kutta_fehlberg78<State>;
  auto ctrl = odeint::make_controlled(tol, tol, Stepper());
  const double t_end = baseline::DURATION;
  State x, dxdt, xnew;
  std::copy(std::begin(baseline::Y0), std::end(baseline::Y0), x.begin());
  g_evals = 0;
  double t = 0.0, dt = 1e-3;
  unsigned long long steps = 0, rejects = 0;
  System sys;
  sys(x, dxdt, t);
  for (;;) {
    const bool last = t + dt >= t_end;
    if (last) dt = t_end - t;
    if (ctrl.try_step(sys, x, dxdt, t, xnew, dt) == odeint::success) {
      x = xnew;
      ++steps;
      if (last) break;
      sys(x, dxdt, t);
    } else {
      ++rejects;
    }
    if (steps + rejects > 50000000ULL) {
      std::fprintf(stderr, "too many steps\n");
      std::exit(1);
    }
  }
  return {x, steps, rejects, g_evals};
}

// CPU time of this thread (s): leaves out the time it waits while another process runs.
double thread_cpu_time() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

bool read_numbers(const std::string& path, std::vector<double>& out) {
  std::ifstream f(path);
  double v;
  while (f >> v) out.push_back(v);
  return !out.empty();
}

double error_norm(const State& y, const std::vector<double>& truth) {
  double e = 0.0;
  for (int i = 0; i < 12; ++i)
    e = std::max(e, std::fabs(y[i] - truth[i]) / std::max(std::fabs(truth[i]), 1.0));
  return e;
}

int cmd_rhs() {
  std::string line;
  double worst_vec = 0.0, worst_comp = 0.0;
  int n = 0, worst_comp_index = -1;
  while (std::getline(std::cin, line)) {
    std::istringstream in(line);
    State y, ref, dy;
    for (double& v : y) in >> v;
    for (double& v : ref) in >> v;
    if (!in) continue;
    derivative(y, dy);
    ++n;
    // relative difference of the whole derivative vector (max norm), and per component
    double scale = 0.0, diff = 0.0;
    for (int i = 0; i < 12; ++i) {
      scale = std::max(scale, std::fabs(ref[i]));
      diff = std::max(diff, std::fabs(dy[i] - ref[i]));
      const double c = std::fabs(dy[i] - ref[i]) / std::max(std::fabs(ref[i]), 1e-300);
      if (c > worst_comp) {
        worst_comp = c;
        worst_comp_index = i;
      }
    }
    worst_vec = std::max(worst_vec, diff / scale);
  }
  std::printf("rhs: %d states; max |dy_peer - dy_samara|_inf / |dy_samara|_inf = %.3e; "
              "largest per-component relative difference %.3e (component %d)\n",
              n, worst_vec, worst_comp, worst_comp_index);
  // the two right-hand sides are one model: they agree to round-off (measured 2.6e-15)
  return (n > 0 && worst_vec < 1e-13) ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string cmd = argc > 1 ? argv[1] : "";
  if (cmd == "rhs") return cmd_rhs();
  if (cmd == "endpoint" && argc == 3) {
    const double tol = std::atof(argv[2]);
    const Flight f = fly(tol);
    for (int i = 0; i < 12; ++i) std::printf(i ? " %.17e" : "%.17e", f.y[i]);
    std::printf("\n");
    std::fprintf(stderr, "peer-rkf78 tol %g: %llu steps, %llu rejected, %llu evaluations\n",
                 tol, f.steps, f.rejects, f.evals);
    return 0;
  }
  if (cmd == "sweep" && argc >= 5) {
    std::vector<double> truth;
    if (!read_numbers(argv[2], truth) || truth.size() != 12) {
      std::fprintf(stderr, "%s: expected 12 numbers\n", argv[2]);
      return 1;
    }
    const int k = std::max(1, std::atoi(argv[3]));
    for (int a = 4; a < argc; ++a) {
      const double tol = std::atof(argv[a]);
      std::vector<double> walls, cpus;
      Flight f{};
      for (int rep = 0; rep < k; ++rep) {
        const auto start = std::chrono::steady_clock::now();
        const double cpu = thread_cpu_time();
        f = fly(tol);
        cpus.push_back(thread_cpu_time() - cpu);
        walls.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      }
      std::printf("sweep peer-rkf78 %s %.6e %.6e %llu %llu %.6e\n", argv[a], median(walls),
                  median(cpus), f.steps, f.evals,
                  error_norm(f.y, truth));
    }
    return 0;
  }
  std::fprintf(stderr, "usage: peer rhs < states | peer endpoint TOL | peer sweep TRUTH K TOL...\n");
  return 2;
}
