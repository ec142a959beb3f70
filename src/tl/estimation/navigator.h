// The autopilot's navigation: from one tick's sensor samples (SensorFrame) to what the
// controller reads -- the helicopter estimate, the deck state and the cable measurement
// (issue 4, docs/model.md section 13). It chains the helicopter filter (HeliEstimator), the
// tether geometry (E14 position, E15 roll/pitch, tether_geometry.h) and the deck filter
// (DeckEstimator). Late samples are solved with the helicopter estimate of the tick they
// were measured at, kept in a ring buffer, so every latency is compensated.
// No plant/ dependency: the navigator and the controller lift out together.
#pragma once

#include <array>
#include <limits>

#include "tl/common/measurements.h"
#include "tl/control/controller_types.h"
#include "tl/estimation/deck_estimator.h"
#include "tl/estimation/heli_estimator.h"
#include "tl/estimation/pos_vel_filter.h"

namespace tl {

struct NavigatorParams {
  double tick_s = 0.02;               // tick of the Step calls (s), > 0
  Vec3 r_HC_H{0.0, 0.0, 0.5};         // cable attachment from the CoM, body axes (m)
  // true: the helicopter estimate is the latest GNSS/AHRS/gyro sample itself, unfiltered
  // (for exact sensors, sensing.ideal); false: HeliEstimator.
  bool heli_passthrough = false;
  // E15 samples with conditioning <= this are counted as degenerate and not fused
  // [decision: 0.05, the cable within about 3 deg of a direction that hides an angle].
  double degenerate_tol = 0.05;
  // E14 and E15 solve nothing from a tether sample taken while the winch's load cell read
  // below this (N; 0: off): a slack tether is shorter than the rope paid out, which the
  // length sensor reads (the anchor placed that much farther down pulls the helicopter after
  // it), and its two ends do not point at each other [decision: 3 N, six times the load
  // cell's default noise (0.5 N), under a third of the least tension commanded. At 1 N, twice
  // the noise, about 2% of a slack rope's samples read taut (paper-real, robust autopilot,
  // seed 3: 42 of 2,006 slack ticks), and each lets E14 place the anchor by the paid-out
  // length (0.19 m off on seed 6 at 0.8 s): 9 of robust-real's 20 measured elastic runs
  // with the plan struck the deck at 1 N, none at 3 N]. The load cell's latest sample at the
  // length sample's arrival (E14) or at the tick it was measured (E15) decides.
  double slack_tension_N = 3.0;
  // The relative state from the tether (deck anchor minus helicopter CoM, N axes): the
  // cable gives r = R_NH (r_HC + l l_hat) to millimetres with no GNSS in it, so a Kalman
  // filter per axis on [r, r_dot] with the input a_deck - a_cmd (the deck filter's
  // acceleration minus the LLC's command) gives the relative position and velocity the
  // controller tracks with, free of the GNSS's noise. The deck position and velocity handed
  // to the controller are the helicopter estimate plus them. false: the deck filter's own.
  bool relative_from_tether = true;
  double rel_meas_sigma_m = 0.003;  // noise of one tether vector sample per axis (m), > 0
  double rel_accel_psd = 0.5;       // white error of the input a_deck - a_cmd (m/s^2/sqrt(Hz)), > 0
  // A tether sample older than this (s) leaves the deck filter's position and velocity, > 0.
  double rel_max_age_s = 0.2;
  HeliEstimatorParams heli;
  DeckEstimatorParams deck;
  void Validate() const;  // throws std::invalid_argument naming the field
};

// The controller's view on one tick, and the raw deck pose of E14/E15 for logging.
struct NavigatorOutput {
  HelicopterEstimate heli;
  DeckState deck;
  CableMeasurement cable;       // latest helicopter-end sample (held through dropouts)
  bool ready = false;           // every estimate has started: the controller may use them
  bool heli_healthy = false;    // HeliEstimator::healthy (true in passthrough once started)
  bool deck_healthy = false;    // DeckEstimatorHealth::healthy
  // Latest E14 position and E15 roll/pitch (NaN before the first), and their ticks.
  Vec3 deck_pos_meas_N = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  double deck_roll_meas_rad = std::numeric_limits<double>::quiet_NaN();
  double deck_pitch_meas_rad = std::numeric_limits<double>::quiet_NaN();
  long long deck_pos_meas_tick = -1, deck_tilt_meas_tick = -1;
  bool deck_pos_fresh = false, deck_tilt_fresh = false;  // new on this tick
};

// Counts since Reset.
struct NavigatorCounters {
  long long tilt_solved = 0;        // E15 samples solved and offered to the deck filter
  long long tilt_degenerate = 0;    // E15 samples refused: conditioning <= degenerate_tol
  long long tilt_inconsistent = 0;  // E15 samples with no real solution
  long long deck_rejected = 0;      // deck samples the filter's gate rejected (its own count)
  long long missing_history = 0;    // late samples whose tick's helicopter estimate was gone
  long long slack_samples = 0;      // E14 and E15 samples not solved: taken on a slack tether
  // What the two filters refused, by the status they returned (none is dropped silently):
  long long stale = 0;              // samples kStale (HeliEstimator or DeckEstimator): ignored
  long long nonfinite = 0;          // samples or inputs kNonFinite: ignored (a held value used)
  long long singular_pitch = 0;     // HeliEstimator::Step kSingularPitch: attitude integrated
                                    // with |cos(pitch)| held at its floor
  long long tick_not_increasing = 0;  // HeliEstimator::Step kTickNotIncreasing: a caller error
};

class Navigator {
 public:
  explicit Navigator(const NavigatorParams& params);  // validates; throws
  void Reset();

  // One tick, ticks increasing by one from 0. a_cmd_N: the acceleration the LLC commanded
  // for the interval that ends at this tick (m/s^2, N); r_fb: the flight computer's own
  // yaw-damper state, passed through. Returns false when the output is not ready yet.
  // No allocation, no throw.
  [[nodiscard]] bool Step(long long tick, const SensorFrame& frame, const Vec3& a_cmd_N,
                          double r_fb);

  const NavigatorOutput& output() const { return out_; }
  const NavigatorCounters& counters() const { return counters_; }
  const NavigatorParams& params() const { return params_; }
  const DeckEstimator& deck() const { return deck_; }
  const HeliEstimator& heli() const { return heli_; }

 private:
  // What was known at one tick, for samples measured then that arrive later.
  struct Snapshot {
    long long tick = -1;
    bool heli_valid = false;
    Vec3 p_NH_N = Vec3::Zero();
    Mat3 R_NH = Mat3::Identity();
    bool cable_valid = false;
    double alpha_rad = 0.0, beta_rad = 0.0, length_m = 0.0;  // the cable sample held at this tick
    bool slack = false;  // the load cell read the tether slack at this tick (slack_tension_N)
    // The samples measured at this tick, once they arrive (later, by each sensor's latency):
    // E14 pairs the helicopter-end angles with the length, E15 with the deck-end angles,
    // all of one tick.
    bool angles_here = false, length_here = false, deck_here = false;
    double alpha_here_rad = 0.0, beta_here_rad = 0.0, length_here_m = 0.0;
    bool length_here_slack = false;  // the tether was slack when that length sample arrived
    double alpha_s_here_rad = 0.0, beta_s_here_rad = 0.0;
  };
  // The ticks whose E14 (helicopter-end angles arrived) or E15 (deck-end angles arrived)
  // waits for the other sample of the same tick, in the order they arrived.
  struct Pending {
    std::array<long long, kHeliHistoryTicks> tick{};
    int head = 0, size = 0;
    void Push(long long t);
    long long Front() const { return tick[static_cast<size_t>(head)]; }
    void Pop();
  };
  // How late a stream's last sample came (ticks), and whether any has.
  struct Lateness {
    long long age = 0;
    bool seen = false;
  };
  static constexpr int kHistory = kHeliHistoryTicks;
  const Snapshot* At(long long tick) const;  // null when tick is not in the buffer
  Snapshot* At(long long tick);
  // The helicopter-end angles (a, b) or the length (a) measured at tick m, as of `now`: that
  // sample; or, once the stream has passed m without one (a sample of m would have come by
  // m + its lateness), the latest measured before m. Returns false while it may still come;
  // *ready false with true: none usable (the stream was not valid at m).
  bool AnglesAt(long long m, long long now, double* alpha, double* beta, bool* ready) const;
  bool LengthAt(long long m, long long now, double* length, bool* ready, bool* slack) const;
  // Which snapshot holds that sample of the stream flagged by `here`: *from (null: none
  // usable; need_valid: the cable must have been valid at m), *held when it is m's held
  // value rather than one measured then. False while it may still come.
  bool SampleOf(long long m, long long now, const Lateness& late, bool Snapshot::*here, bool need_valid,
                const Snapshot** from, bool* held) const;
  Pending e14_pending_, e15_pending_;
  // The first of q whose tick is still in the history (those gone are counted as
  // missing_history and dropped); null when none is left.
  const Snapshot* PendingFront(Pending* q);
  Lateness angles_late_, length_late_;
  void SolveE14(long long now);
  void SolveE15(long long now, const SensorFrame& f);

  NavigatorParams params_;
  HeliEstimator heli_;
  DeckEstimator deck_;
  std::array<Snapshot, kHistory> history_{};
  NavigatorOutput out_;
  NavigatorCounters counters_;
  double roll_prev_rad_ = 0.0, pitch_prev_rad_ = 0.0;  // last solved E15, for its root choice
  // The relative filter: per N axis r (p_m) and r_dot (v_mps), at the last Step.
  std::array<PosVelFilter, 3> rel_{};
  bool rel_started_ = false;
  long long rel_last_fix_tick_ = -1;
  void RelativeStep(long long tick, const Vec3& a_cmd_N, const Vec3* r_meas_N, long long meas_tick);
  // Counts a helicopter-filter or deck-filter status other than the expected ones.
  void Count(HeliEstimatorStatus s);
  void Count(DeckUpdateStatus s);
  bool heli_started_ = false;
};

}  // namespace tl
