#pragma once
/// The bounds of every number a user gives the programs: usv-sim's options, scenario files
/// (docs/scenarios.md), usv-fw's options and configuration files (docs/firmware.md). Defined once
/// here, with the reason for each; the table with the same reasons is docs/scenarios.md, "Input
/// bounds". The checks return a status; the parsers (firmware/src/key_value_file.*, sim_host/cli_*)
/// word the message. constexpr data and plain functions: no heap, no exceptions, no OS header.
#include <cmath>

namespace usv::bounds {

/// An interval of real numbers; both ends closed unless marked open.
struct Range {
  double min = 0.0;
  double max = 0.0;
  bool min_open = false;
  bool max_open = false;
};

/// A closed interval of whole numbers.
struct IntRange {
  long min = 0;
  long max = 0;
};

enum class Check : unsigned char {
  kOk,
  kNotFinite,   ///< NaN or an infinity: refused everywhere
  kOutOfRange,
};

inline Check check(double x, const Range& r) {
  if (!std::isfinite(x)) return Check::kNotFinite;
  const bool above = r.min_open ? x > r.min : x >= r.min;
  const bool below = r.max_open ? x < r.max : x <= r.max;
  return above && below ? Check::kOk : Check::kOutOfRange;
}

constexpr bool contains(const IntRange& r, long x) { return x >= r.min && x <= r.max; }

inline constexpr double kTwoPi = 6.283185307179586;

// ---- Run length (usv-sim; usv-fw --bench-loop) and the control period (both programs) ----

/// Control period h. Below 0.01 s the plant's RK4 substep (at most 10 ms) is the period itself;
/// the MPC's prediction (Np = 40 steps below 0.075 s, ctl::horizon_for) covers 0.4 s at 0.01 s
/// and shrinks with h, far under the 2 s docs/mpc.md needs (at 1 ms: 40 ms, a follower does not
/// converge in 20 s and the run is 11x slower than real time).
/// At most 1 s: a vessel at 2 m/s moves 2 m between two commands.
inline constexpr Range kPeriodS{0.01, 1.0};
/// Run length: a day at most; at least one control period (check_run_length).
inline constexpr Range kDurationS{0.0, 86400.0, true, false};
/// duration / period: every control period keeps a record of about 2-3 KB (states, commands,
/// the CSV row; lock-step adds its status frames), so at most about 3 GB. 86400 s at the default
/// 0.1 s is 864 000 periods; at 0.01 s the longest run is 10 000 s.
inline constexpr double kMaxControlPeriods = 1e6;

enum class RunLength : unsigned char { kOk, kShorterThanPeriod, kTooManyPeriods };

/// For a duration and a period each inside its Range.
inline RunLength check_run_length(double duration_s, double period_s) {
  if (!(duration_s >= period_s)) return RunLength::kShorterThanPeriod;
  if (!(duration_s / period_s <= kMaxControlPeriods)) return RunLength::kTooManyPeriods;
  return RunLength::kOk;
}

// ---- Where the vessels are and how fast the leader's path goes (both files) ----

/// The firmware's position check refuses a fix farther than this from the local origin
/// (docs/firmware.md, sensor checks): initial positions, path origins and centres, radii and
/// amplitudes stay inside it.
inline constexpr double kMaxDistanceFromOriginM = 20000.0;
inline constexpr Range kLengthM{-kMaxDistanceFromOriginM, kMaxDistanceFromOriginM};
inline constexpr Range kRadiusM{0.0, kMaxDistanceFromOriginM, true, false};
/// The firmware's speed check refuses |u|, |v| above this: a path faster than it could not be
/// followed by a vessel whose own sensors pass (line |v|, circle R |w|, sine the peak of
/// sqrt(s^2 + (A w)^2)).
inline constexpr double kMaxSpeedMps = 10.0;
/// The firmware's rate checks refuse |p|, |r| above this: a circle's heading turns at w.
inline constexpr double kMaxRateRadps = 5.0;
inline constexpr Range kOmegaRadps{-kMaxRateRadps, kMaxRateRadps};
/// Headings and phases: one turn either way (every angle has an equal one inside it).
inline constexpr Range kAngleRad{-kTwoPi, kTwoPi};
/// Formation offsets L_j, each component: a follower more than 1000 m from its slot is
/// "diverged" in the simulator (sim_host/simulation.cpp), so a larger offset is a run that
/// diverges at t = 0.
inline constexpr Range kOffsetM{-1000.0, 1000.0};

// ---- The controller (both files) ----

/// Each entry of the MPC state weight Q, against R = 1. Table 2's largest is 1e4; at either end
/// (all eight 1e-3, or all 1e6) every QP of a 40 s case-2 run is optimal. Beyond them the
/// Hessian S'QS + R spans more than the nine orders of magnitude tried.
inline constexpr Range kQWeight{1e-3, 1e6};
/// Tracking differentiator alpha and its switching distance beta.
inline constexpr Range kTdSpeedFactorRadps{1e-3, 100.0};
inline constexpr Range kTdTriggerM{0.0, 100.0};
/// d_safe of the separation rows, centre to centre (0: off); beyond 50 m a formation's own slots
/// (bounds::kOffsetM) could not all keep it.
inline constexpr Range kSeparationM{0.0, 50.0};
/// The differentiator takes explicit Euler steps of h: its double pole at 1 - alpha h
/// overshoots above alpha h = 1 and diverges above 2.
inline constexpr double kMaxTdSpeedTimesPeriod = 1.0;
inline bool td_step_ok(double td_speed_factor_radps, double period_s) {
  return td_speed_factor_radps * period_s <= kMaxTdSpeedTimesPeriod;
}
/// Observer gains lambda1, lambda2 as a multiple of Table 2's (usv-sim --observer-gain too).
inline constexpr Range kObserverGainScale{1e-3, 100.0};

// ---- The simulator's scenario (scenario files and usv-sim options) ----

/// Convergence band eps: positive (an error is inside when below it); under the 1000 m at which
/// a run is called diverged, or a diverged run would count as converged.
inline constexpr Range kBandM{0.0, 1000.0, true, true};
/// Disturbance scale: at 10 the surge disturbance (up to 6 N x scale) exceeds the 50 N thrust.
inline constexpr Range kDisturbanceScale{0.0, 10.0};
inline constexpr IntRange kCaseId{0, 3};
/// Followers of one leader: the control path keeps per-vessel arrays of this size (no heap).
inline constexpr IntRange kFollowers{1, 8};
/// When a formation change happens: inside a day's run.
inline constexpr Range kReconfigureAtS{0.0, 86400.0};

// ---- A vessel's model (Table 1), per vessel in scenario files, `model.*` in firmware files ----

/// Rigid-body mass, weight and inertias: positive (a vessel of none is not physical); a small
/// USV is tens of kilograms, a tonne-sized hull ten thousand times Table 1's is far outside
/// anything the input limits of Table 2 could move.
inline constexpr Range kMassKg{0.0, 1e4, true, false};
inline constexpr Range kWeightN{0.0, 1e5, true, false};
inline constexpr Range kInertiaKgm2{0.0, 1e4, true, false};
/// Added-mass derivatives (negative by convention: X_udot < 0 adds mass); the totals
/// m - X_udot, ... must stay positive, checked beside the ranges.
inline constexpr Range kAddedMass{-1e4, 1e4};
/// Damping coefficients: none is negative (a negative one feeds energy in).
inline constexpr Range kDamping{0.0, 1e5};
/// Centres of gravity and buoyancy, metres below the waterline reference.
inline constexpr Range kCentreHeightM{-10.0, 10.0};

// ---- The firmware configuration and usv-fw's options ----

/// Vessel 0 leads; 1 .. 8 follow (the fleet's compile-time maximum, sim_host/scenario.hpp).
inline constexpr IntRange kVessel{0, 8};
/// NMEA 2000 node addresses (254 is null, 255 global).
inline constexpr IntRange kCanAddress{0, 253};
/// Sensor and leader timeouts: a timeout of 0 would call every sample stale; a minute at most.
inline constexpr Range kTimeoutS{0.0, 60.0, true, false};
inline constexpr Range kFailsafeHoldS{0.0, 60.0};
/// The local tangent plane is not defined at the poles.
inline constexpr Range kLatitudeDeg{-89.0, 89.0};
inline constexpr Range kLongitudeDeg{-180.0, 180.0};
inline constexpr Range kMaxThrustN{1e-3, 1e6};
inline constexpr Range kRudderMomentNmPerRad{1e-3, 1e6};
inline constexpr Range kMaxRudderRad{1e-3, 1.5};
inline constexpr IntRange kActuatorInstance{0, 252};
inline constexpr IntRange kFifoPriority{0, 99};
inline constexpr IntRange kCpu{-1, 1023};
/// Receive drain bound per cycle (three vessels send about 55 frames a cycle).
inline constexpr IntRange kFramesPerCycle{1, 1024};
/// The fleet link (docs/link.md): ids, ports and ages.
inline constexpr IntRange kFleetId{0, 65535};
inline constexpr IntRange kFleetVessels{1, 9};
inline constexpr IntRange kUdpPort{1, 65535};
/// Datagrams older than this are refused; an hour at most (a sender's clock an hour off is broken).
inline constexpr Range kLinkMaxAgeS{0.0, 3600.0, true, false};
/// The held trajectory's ages for the degraded behaviour and for the failsafe.
inline constexpr Range kLinkDegradedAfterS{0.0, 60.0, true, false};
inline constexpr Range kLinkFailsafeAfterS{0.0, 600.0, true, false};
/// usv-fw --cycles.
inline constexpr IntRange kCycles{1, 1000000000};

// ---- Sensors: the simulator's profile files and the firmware's `estimator.*` keys ----

/// A sensor's rate: positive (0 would be a sensor never sampled), at most the 100 Hz of the
/// fastest NMEA 2000 PGN the sensor set sends.
inline constexpr Range kSensorRateHz{0.0, 100.0, true, false};
/// A measurement's age when it arrives: half a second at most, five control periods at 0.1 s.
inline constexpr Range kSensorLatencyS{0.0, 0.5};
/// A GNSS position error, white or wandering, per axis: 100 m is far worse than a receiver
/// without any correction.
inline constexpr Range kGnssSigmaM{0.0, 100.0};
/// The GNSS wander's correlation time: positive (the Gauss-Markov decay divides by it), a day at
/// most.
inline constexpr Range kGnssWanderTimeS{0.0, 86400.0, true, false};
/// The gyro bias random walk's PSD, (rad/s)^2/s: 1e-2 walks 0.1 rad/s in a second, no gyro.
inline constexpr Range kGyroBiasWalk{0.0, 1e-2};
/// The estimator's position sigma past which the estimate is not usable (the failsafe's).
inline constexpr Range kPositionSigmaLimitM{0.0, 1000.0, true, false};

// ---- usv-sim's counts and HIL options ----

/// usv-sim sweep --runs: each run keeps a summary; a million is days of computing.
inline constexpr IntRange kSweepRuns{1, 1000000};
inline constexpr IntRange kSweepIndex{0, 100000000};
/// Seeds (--seed, --sweep-seed, --random-faults): 31 bits.
inline constexpr IntRange kSeed{0, 2147483647};
/// Worker threads (0: all cores).
inline constexpr IntRange kThreads{0, 256};
/// usv-sim tune-pid --iterations.
inline constexpr IntRange kTuneIterations{0, 1000000};
/// usv-sim hil --command-timeout: as the firmware's timeouts.
inline constexpr Range kCommandTimeoutS = kTimeoutS;
/// usv-sim hil --wait-leader: up to an hour; the waiting phase's records are reserved for it.
inline constexpr Range kWaitLeaderS{0.0, 3600.0, true, false};

}  // namespace usv::bounds
