// Inputs of the vehicle–track model: the physics (vehicle, track, contact, defect) and the
// numerics (time integration, receptance). All values SI. The defaults are the Brussels T2000
// values of datasets/brussels_t2000 (see its PROVENANCE.md); a case file must give the physical
// values explicitly (docs/input.md).
//
// Modelling convention: the track is symmetric, so one rail is modelled. Vehicle values are
// given per bogie (masses, inertia, secondary suspension) and per axle (unsprung mass, primary
// suspension) as for the whole vehicle; the model puts half of each on the modelled rail. Track
// support values (railpad, sleeper mass, ballast) are per rail seat, i.e. per half sleeper.
#pragma once

#include <string>
#include <vector>

namespace railvib::vehicle_track {

/// One end bogie of the tram with its share of the carbody, at constant speed.
/// Degrees of freedom: carbody bounce, bogie bounce and pitch, front and rear wheel bounce.
struct VehicleModel {
  double speed_m_per_s = 8.3333;                ///< V [m/s]; >= 0 (30 km/h as in the case file)
  double carbody_mass_kg = 8400.0;              ///< M_c, carbody share on the bogie [kg]
  double bogie_mass_kg = 2000.0;                ///< M_b [kg]
  double bogie_pitch_inertia_kg_m2 = 700.0;     ///< J_b about the bogie centre [kg m²]
  double wheelbase_m = 1.70;                    ///< L_b [m]
  double front_axle_mass_kg = 500.0;            ///< unsprung mass, front axle, both wheels [kg]
  double rear_axle_mass_kg = 500.0;             ///< unsprung mass, rear axle, both wheels [kg]
  double motor_mass_kg = 500.0;                 ///< motor rigidly fixed to the front axle [kg]
  double primary_stiffness_n_per_m = 1.343e7;   ///< k_1 per axle [N/m]
  double primary_damping_n_s_per_m = 8.07e3;    ///< c_1 per axle [N s/m]
  double secondary_stiffness_n_per_m = 9.94e5;  ///< k_2 per bogie [N/m]
  double secondary_damping_n_s_per_m = 3.65e4;  ///< c_2 per bogie [N s/m]
  double wheel_radius_m = 0.34;                 ///< R_w, for geometric filtering [m]
  double front_axle_start_x_m = -0.8583;        ///< x of the front axle at t = 0 [m]
  double gravity_m_per_s2 = 9.81;               ///< g [m/s²]
};

/// Ballasted track: Euler–Bernoulli rail (Hermite elements) on discrete sleepers. Sleeper k
/// (0-based) lies at x_k = (k − ⌊N/2⌋) d, so the centre sleeper is at x = 0.
struct TrackModel {
  int sleeper_count = 100;                       ///< N
  double sleeper_spacing_m = 0.60;               ///< d [m]
  int elements_per_span = 4;                     ///< N_n rail elements between sleepers
  double rail_youngs_modulus_pa = 2.10e11;       ///< E_r [Pa]
  double rail_second_moment_m4 = 3.055e-5;       ///< I [m⁴]
  double rail_mass_per_length_kg_per_m = 60.34;  ///< m_r [kg/m]
  double sleeper_mass_kg = 125.5;                ///< m_s, half sleeper [kg]
  double railpad_stiffness_n_per_m = 6.5e7;      ///< k_p per rail seat [N/m]
  double railpad_damping_n_s_per_m = 7.5e4;      ///< c_p per rail seat [N s/m]
  double ballast_stiffness_n_per_m = 1.3775e8;   ///< k_b per half sleeper [N/m]
  double ballast_damping_n_s_per_m = 5.88e4;     ///< c_b per half sleeper [N s/m]
  /// Rail damping ratio ζ_r at the pinned–pinned frequency ω_pp, as stiffness-proportional
  /// damping C_rail = (2 ζ_r / ω_pp) K_rail, so ζ(ω) = ζ_r ω / ω_pp [-]; 0.01 ≈ loss factor 0.02.
  double rail_damping_ratio = 0.01;
  /// Each sleeper carries this many rail seats (2: both rails of a symmetric track); the
  /// sleeper force on the soil is this times the ballast force of the modelled half sleeper.
  int rails_per_sleeper = 2;

  /// Pinned–pinned angular frequency ω_pp = (π/d)² √(EI/m) [rad/s].
  [[nodiscard]] double pinned_pinned_rad_per_s() const;

  [[nodiscard]] double sleeper_x_m(int k) const { return (k - sleeper_count / 2) * sleeper_spacing_m; }
};

enum class ContactLaw {
  linear,  ///< F = P_0 + k_H (δ − δ_0), linearised about the static load (as in K2009)
  hertz,   ///< F = C_H δ^{3/2} for δ > 0, zero when the wheel leaves the rail
};

struct ContactModel {
  ContactLaw law = ContactLaw::linear;
  double hertz_constant_n_per_m1p5 = 8.70e10;  ///< C_H [N/m^{3/2}]
  /// k_H of the linear law [N/m]; <= 0 means k_H = 1.5 C_H^{2/3} P_0^{1/3} per wheel.
  double linear_stiffness_n_per_m = 0.0;
};

enum class DefectKind {
  none,
  step,          ///< rail head rises by height_m over length_m, then stays up
  bump,          ///< h (1 − cos(2π s/l))/2 over length_m
  dipped_joint,  ///< V-shaped dip of depth height_m, total length length_m
  measured,      ///< profile from CSV (x_m, height_m), linear interpolation
};

struct DefectModel {
  DefectKind kind = DefectKind::step;
  double x_m = 0.0;                      ///< where the defect starts [m]
  double height_m = 1.0e-3;              ///< step height, bump height or dip depth [m]
  double length_m = 5.0e-3;              ///< ramp, bump or dip length [m]
  std::vector<double> profile_x_m;       ///< measured profile abscissae (increasing) [m]
  std::vector<double> profile_height_m;  ///< measured heights (up positive) [m]
  /// Replace h(x) by the path of the lowest point of a wheel of radius R_w rolling on it.
  bool wheel_radius_filter = true;
};

/// Numerics of the time integration (SUNDIALS IDA, variable-order BDF).
struct IntegrationOptions {
  double duration_s = 0.6;                     ///< simulated time [s]
  double output_step_s = 1.0e-4;               ///< sampling of the outputs [s]
  double relative_tolerance = 1.0e-4;          ///< IDA rtol
  double displacement_tolerance_m = 1.0e-8;    ///< IDA atol of displacements [m] (rad for θ)
  double velocity_tolerance_m_per_s = 1.0e-5;  ///< IDA atol of velocities [m/s]
  /// Largest internal step [s]; <= 0: automatic, min(1 ms, d / (20 V)), and the shortest
  /// defect feature / (4 V) while a wheel crosses the defect (see StepLimits).
  double max_step_s = 0.0;
  long max_steps = 2000000;  ///< IDA step budget for the whole run (checked at each output)
  /// Highest BDF order. BDF1–2 are A-stable; orders 3–5 are not, and the undamped
  /// high-frequency rail modes then force tiny steps (docs/theory.md §5).
  int max_order = 2;
  /// Start with the velocities of the load moving quasi-statically (no start-up transient).
  bool quasi_static_start = true;
};

enum class ReceptancePosition { sleeper, midspan };

struct ReceptanceOptions {
  ReceptancePosition position = ReceptancePosition::midspan;
  double fmin_hz = 10.0;
  double fmax_hz = 2000.0;
  double df_hz = 5.0;
};

/// Everything `railvib track` and `railvib receptance` read from a case.
struct TrackCase {
  std::string title = "Brussels T2000, 1 mm rail step at 30 km/h";
  VehicleModel vehicle;
  TrackModel track;
  ContactModel contact;
  DefectModel defect;
  IntegrationOptions integration;
  ReceptanceOptions receptance;
};

[[nodiscard]] const char* to_string(ContactLaw law);
[[nodiscard]] const char* to_string(DefectKind kind);
[[nodiscard]] const char* to_string(ReceptancePosition position);

}  // namespace railvib::vehicle_track
