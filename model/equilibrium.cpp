#include "model/equilibrium.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "model/format.hpp"

namespace vsopt::model {
namespace {

double TyreStaticForce(const Axle& axle, double deflection_m) {
  return deflection_m > 0.0 ? std::max(0.0, axle.tyre.force(deflection_m)) : 0.0;
}
double TyreStaticSlope(const Axle& axle, double deflection_m) {
  return deflection_m > 0.0 ? axle.tyre.force.Slope(deflection_m) : 0.0;
}
double SuspensionStaticSlope(const Axle& axle, double s) {
  double k = axle.spring.Slope(s);
  if (axle.bump_stop && s > axle.bump_stop->x().front()) k += axle.bump_stop->Slope(s);
  return k;
}

struct AxleSolution {
  double s = 0.0;          // m
  double force = 0.0;      // N, suspension force
  double stiffness = 0.0;  // N/m, dF/dD of spring and tyre in series
};

// Wheel balance at total compression D: f(s) = tyre(D - s) - G(s) - m g = 0, f decreasing in s
// for rising curves. Bracketed Newton: exact in a few steps on piecewise-linear curves.
AxleSolution SolveAxle(const Axle& axle, double total_m, double g, int index) {
  const double weight = axle.unsprung_mass_kg * g;
  auto f = [&](double s) {
    return TyreStaticForce(axle, total_m - s) - StaticSuspensionForce(axle, s) - weight;
  };
  double hi = total_m;  // tyre unloaded: f = -G - m g
  double f_hi = f(hi);
  double step = 0.01;
  while (f_hi >= 0.0 && step < 1e3) {  // a preloaded spring pushing the body up: look above
    hi += step;
    step *= 2.0;
    f_hi = f(hi);
  }
  double lo = hi - 0.01;
  double f_lo = f(lo);
  step = 0.02;
  while (f_lo <= 0.0 && step < 1e3) {
    lo -= step;
    step *= 2.0;
    f_lo = f(lo);
  }
  if (!(f_hi < 0.0 && f_lo > 0.0)) {
    throw StaticEquilibriumError(index, "static equilibrium: no balance of axle " +
                                            std::to_string(index + 1) +
                                            " (do its spring and tyre curves rise?)");
  }
  double s = 0.5 * (lo + hi);
  for (int iteration = 0; iteration < 200; ++iteration) {
    const double fs = f(s);
    if (fs == 0.0) break;
    if (fs > 0.0)
      lo = s;
    else
      hi = s;
    const double slope = -TyreStaticSlope(axle, total_m - s) - SuspensionStaticSlope(axle, s);
    double next = slope < 0.0 ? s - fs / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (next == s || hi - lo < 1e-15) break;
    s = next;
  }
  AxleSolution out;
  out.s = s;
  out.force = StaticSuspensionForce(axle, s);
  const double ks = SuspensionStaticSlope(axle, s);
  const double kt = TyreStaticSlope(axle, total_m - s);
  out.stiffness = (ks > 0.0 && kt > 0.0) ? ks * kt / (ks + kt) : 0.0;
  return out;
}

}  // namespace

double StaticSuspensionForce(const Axle& axle, double s) {
  double force = axle.spring(s) + axle.damper(0.0);
  if (axle.bump_stop && s > axle.bump_stop->x().front()) force += (*axle.bump_stop)(s);
  return force;
}

StaticEquilibrium SolveStaticEquilibrium(const Vehicle& vehicle) {
  if (auto problem = Problem(vehicle)) throw std::invalid_argument("vehicle: " + *problem);
  const int n = static_cast<int>(vehicle.axles.size());
  const double g = vehicle.gravity_m_per_s2;
  const double weight = vehicle.body_mass_kg * g;
  double length = 1.0;  // m, scale of the moment residual
  if (n > 1) length = vehicle.axles.front().x_m - vehicle.axles.back().x_m;

  // Unknowns: D_k = a + b x_k, a = -z0, b = -theta0 (b = 0 for one axle: a quarter car).
  std::vector<AxleSolution> sol(n);
  auto evaluate = [&](double a, double b, double& r1, double& r2) {
    r1 = -weight;
    r2 = 0.0;
    for (int k = 0; k < n; ++k) {
      const double x = vehicle.axles[k].x_m;
      sol[k] = SolveAxle(vehicle.axles[k], a + b * x, g, k);
      r1 += sol[k].force;
      r2 += x * sol[k].force;
    }
    if (n == 1) r2 = 0.0;
  };
  auto norm = [&](double r1, double r2) { return std::hypot(r1, r2 / length); };

  double a = 0.1, b = 0.0, r1 = 0.0, r2 = 0.0;
  evaluate(a, b, r1, r2);
  const double tolerance = 1e-11 * weight;
  for (int iteration = 0; iteration < 100 && norm(r1, r2) > tolerance; ++iteration) {
    double j11 = 0.0, j12 = 0.0, j22 = 0.0;
    for (int k = 0; k < n; ++k) {
      const double x = vehicle.axles[k].x_m;
      j11 += sol[k].stiffness;
      j12 += sol[k].stiffness * x;
      j22 += sol[k].stiffness * x * x;
    }
    double da = 0.0, db = 0.0;
    if (n == 1) {
      if (!(j11 > 0.0)) throw StaticEquilibriumError(-1, "static equilibrium: zero stiffness");
      da = -r1 / j11;
    } else {
      const double det = j11 * j22 - j12 * j12;
      if (!(det > 0.0)) {
        // Safeguard: a zero slope (tyre off the ground, flat curve): push the body down.
        da = r1 < 0.0 ? 0.01 : -0.01;
      } else {
        da = -(j22 * r1 - j12 * r2) / det;
        db = -(-j12 * r1 + j11 * r2) / det;
      }
    }
    // Backtracking: halve the step until the residual falls.
    const double before = norm(r1, r2);
    double t = 1.0;
    double na = a, nb = b, n1 = r1, n2 = r2;
    for (int halving = 0; halving < 40; ++halving, t *= 0.5) {
      na = a + t * da;
      nb = b + t * db;
      evaluate(na, nb, n1, n2);
      if (norm(n1, n2) < before) break;
    }
    a = na;
    b = nb;
    r1 = n1;
    r2 = n2;
  }
  if (!(norm(r1, r2) <= tolerance * 10.0)) {
    throw StaticEquilibriumError(
        -1, "static equilibrium not found (residual " + FormatRounded(norm(r1, r2)) + " N)");
  }
  evaluate(a, b, r1, r2);
  StaticEquilibrium eq;
  eq.body_bounce_m = -a;
  eq.body_pitch_rad = -b;
  for (int k = 0; k < n; ++k) {
    const double total = a + b * vehicle.axles[k].x_m;
    eq.suspension_compression.push_back(sol[k].s);
    eq.tyre_deflection.push_back(total - sol[k].s);
    eq.suspension_force.push_back(sol[k].force);
    eq.tyre_force.push_back(TyreStaticForce(vehicle.axles[k], total - sol[k].s));
  }
  return eq;
}

}  // namespace vsopt::model
