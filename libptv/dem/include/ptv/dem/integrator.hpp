#pragma once
// Velocity-Verlet integrator with rotation (LAMMPS fix nve/sphere order) and
// the contact pair loop, written once and instantiated per (Law x Friction).
//
// Contacts: a Verlet half-list of grain pairs and a list of grain/fixed-sphere
// pairs, both rebuilt from cell grids when a grain has moved more than skin/2;
// shear history lives beside each list entry and is carried over on rebuild.
// Side walls are analytic. An effect the scene did not ask for is not in the
// compiled loop: without friction there is no history, no torque, no omega.
#include <array>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "ptv/dem/contact.hpp"
#include "ptv/dem/world.hpp"

namespace ptv::dem {

/// Fewest time steps per collision a run accepts (t_c/dt): below it velocity
/// Verlet does not resolve a contact (docs/dem.md, "Time step and softening").
inline constexpr double kMinStepsPerCollision = 5;

struct IntegratorOptions {
  double dt = 4e-4;            ///< time step, sqrt(d/g); checked against t_c by make_integrator
  double skin = 0.3;           ///< Verlet skin, d
  double max_overlap = 0.2;    ///< overlap beyond this (d) is an instability
  double max_speed = 100.0;    ///< speed beyond this (sqrt(g d)) is an instability
  /// Grain-grain collision time, sqrt(d/g); 0: make_integrator computes it for
  /// the smallest grains of the world at reference_speed.
  double t_c = 0;
  double reference_speed = 3;  ///< impact speed (sqrt(g d)) of the Hertz t_c when t_c = 0
  int check_every = 50;        ///< steps between NaN / speed checks
  /// Threads of the force loop, the integration and the list search (>= 1;
  /// docs/dem.md "Two threads"). Results are deterministic
  /// for a given count; different counts differ by round-off only (the
  /// forces are summed in another order); 1 is the serial loop.
  int threads = 1;
};

/// A pair (i, j) as found by a contact search: i < j for grain pairs; for
/// fixed pairs j indexes World::fixed.
struct Pair {
  std::int32_t i, j;
  bool operator==(const Pair&) const = default;
  bool operator<(const Pair& o) const { return i != o.i ? i < o.i : j < o.j; }
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  /// Advances `steps` velocity-Verlet steps. Throws NumericalError on NaN,
  /// excessive overlap or speed, naming step, grain, value and a remedy.
  virtual void run(std::int64_t steps) = 0;
  /// Recomputes forces at the current state without advancing (and without
  /// touching the history); call after editing the world by hand.
  virtual void refresh() = 0;
  /// Forces a contact-list rebuild at the next step (after editing positions,
  /// toggling fixed spheres).
  virtual void invalidate() = 0;
  /// Removes the flagged grains (remove[i] != 0), keeping order and the
  /// history of the remaining contacts.
  virtual void remove_grains(const std::vector<std::uint8_t>& remove) = 0;

  virtual bool has_friction() const = 0;
  virtual const char* law_name() const = 0;
  /// Entries holding a tangential history (0 without friction).
  virtual std::size_t history_size() const = 0;
  /// Sum of |shear| over grain-grain contacts currently touching (diagnostic).
  virtual std::vector<Pair> touching_grain_pairs() const = 0;
  virtual std::vector<Pair> touching_fixed_pairs() const = 0;
  /// Shear history of grain pair (i, j) (i < j), or {0,0} when absent.
  virtual std::array<double, 2> shear_of(std::int32_t i, std::int32_t j) const = 0;
  virtual std::int64_t rebuilds() const = 0;

  /// Sum of kinetic (translational + rotational) energy, m g d.
  virtual double kinetic_energy() const = 0;

  /// Binary state of the contact lists (for bit-identical resume).
  virtual void save(std::ostream& out) const = 0;
  virtual void load(std::istream& in) = 0;

  const IntegratorOptions& options() const { return options_; }
  World& world() { return world_; }
  const World& world() const { return world_; }

 protected:
  Integrator(World& world, const ContactParams& params, const IntegratorOptions& options)
      : world_(world), params_(params), options_(options) {}
  World& world_;
  ContactParams params_;
  IntegratorOptions options_;
};

/// Chooses the compiled (Law x Friction) variant the parameters ask for.
/// Allocates omega/torque only with friction. The world must outlive it.
/// Refuses (ConfigError) a dt above t_c / kMinStepsPerCollision, with t_c from
/// options.t_c or, when 0, from the contact law for the world's smallest
/// grain pair; sets options().t_c to the value used.
std::unique_ptr<Integrator> make_integrator(World& world, const ContactParams& params,
                                            const IntegratorOptions& options);

/// O(N^2) reference contact search: grain pairs (i < j) with
/// r < Ri + Rj + cutoff_extra, and grain/active-fixed pairs likewise. Sorted.
std::vector<Pair> brute_force_grain_pairs(const World& world, double cutoff_extra);
std::vector<Pair> brute_force_fixed_pairs(const World& world, double cutoff_extra);

/// Cell-grid contact search (what the integrator uses), same contract.
std::vector<Pair> cell_grain_pairs(const World& world, double cutoff_extra);
std::vector<Pair> cell_fixed_pairs(const World& world, double cutoff_extra);

}  // namespace ptv::dem
