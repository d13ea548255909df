// ControllerConfig: every gain, limit, timeout and threshold of the homing controller.
#pragma once

#include <cstdint>
#include <vector>

#include "base/result.hpp"
#include "control/current_observer.hpp"
#include "control/failsafe.hpp"
#include "control/pid.hpp"
#include "control/thruster_allocator.hpp"

namespace ssl::control {

// When SEARCH moves to the next depth of its list.
enum class DepthStep : std::uint8_t {
  kFullTurn,  // after each full turn (2 pi of measured yaw)
  kTimer,     // every search.step_period_s
};

// What DOCKED does once the collision sensor fired.
enum class DockedAction : std::uint8_t {
  kPress,    // keep the bumper on the board: a small surge into it, heading and depth held,
             // sway the current's learnt force; no contact for contact_loss_s -> back off, LOST
  kStop,     // thrusters off
  kHold,     // hold heading and depth, no surge
  kBackOff,  // reverse for docked.backoff_s, then hold
};

// How SEARCH covers ground.
enum class SearchPattern : std::uint8_t {
  kSpin,             // spin in place (the paper's search)
  kExpandingSquare,  // spin, then timed legs of an expanding square, spinning at each corner
};

struct SearchConfig {
  double yaw_rate_rad_s = 0.2;  // constant spin rate (sign: direction; > 0 turns right)
  // How far the yaw demand may lead the measured yaw (rad): if the vehicle cannot turn at the
  // rate (current, saturation), the demand waits rather than winding up.
  double max_yaw_lead_rad = 0.5;
  std::vector<double> depths_m = {1.0};  // the depths stepped through, in order, cyclically
  DepthStep depth_step = DepthStep::kFullTurn;
  double step_period_s = 60.0;  // for kTimer
  // kExpandingSquare: a target beyond the camera's reach from where the search starts is
  // never found by spinning in place. After spins_per_stop full turns with nothing seen the
  // vehicle transits a leg at transit_surge_n, then spins again; the legs turn 90 degrees (in
  // the spin's direction) and last 1, 1, 2, 2, 3, 3 ... x leg_s, up to max_legs, after which
  // it spins where it is. Legs are timed: there is no position sensing to close a square
  // on. The default spins, as the paper's tank trials and the scenarios expect.
  SearchPattern pattern = SearchPattern::kSpin;
  int spins_per_stop = 1;
  double leg_s = 10.0;
  double transit_surge_n = 5.0;
  int max_legs = 12;
  // SEARCH lasting longer than this (s; 0: never) gives up: the failsafe's abort (SAFE with
  // failsafe.abort_action, latched), so a vehicle that cannot find its target comes home.
  double give_up_s = 0.0;
  // Once the current observer (controller.current) knows the current and the vehicle's
  // position relative to the last target, the spins hold that position (the current's drag
  // fed forward, turned into the body frame as the vehicle turns, plus hold_gain_per_s
  // towards the point, at most hold_speed_m_s) and the legs are driven over the ground, the
  // current's drag cancelled: a spin in 0.35 m/s used to end ~10 m downstream. false: the
  // spins and legs ignore the current, as before.
  bool hold_position = true;
  double hold_gain_per_s = 0.2;
  double hold_speed_m_s = 0.3;
};

struct TargetConfig {
  double min_confidence = 0.5;  // the tracker's estimate counts as "seen" from this confidence
  double max_age_s = 0.5;       // and when it is at most this old
  // ALIGN and HOME ride out a target unseen for up to this long (s) before LOST: heading and
  // depth held, no surge or sway (what LOST does), but the state kept (ALIGN's dwell, HOME's
  // PIDs). At the edge of the detection range a 5 px pattern is found every other frame or
  // so: over the first 60 s of experiment A (10 seeds, lock-step) the state went to LOST 29
  // times with 0 s, 8 with 1 s, 4 with 2 s. 0: LOST at once.
  double lost_grace_s = 2.0;
};

struct AlignConfig {
  double tolerance_rad = 0.0873;  // |bearing| within this (5 degrees)...
  double dwell_s = 1.0;           // ...continuously for this long -> HOME
};

struct HomeConfig {
  double standoff_m = 2.0;  // range to hold; 0: DOCK (approach until contact)
  // Surge is scaled by cos(bearing) and cut beyond this |bearing| (rad), so the vehicle turns
  // towards the target before driving at it.
  double max_bearing_for_surge_rad = 0.5;
  bool track_target_depth = true;  // depth demand follows the target's depth (else held)
  double depth_offset_m = 0.0;     // added to the target's depth
  // DOCK only: the least forward force (N) while approaching, so the vehicle reaches contact
  // (the surge PID's output vanishes as the range does)...
  double dock_min_surge_n = 10.0;
  // ...and, when the target is lost within this range (m; the camera cannot see it that close),
  // keep the last heading and depth and that surge for up to dock_blind_timeout_s.
  double dock_blind_range_m = 0.6;
  double dock_blind_timeout_s = 5.0;
  // DOCK only: the last stretch is slow, so the bumper touches at a speed it takes without
  // bouncing off (the scenarios ask <= 0.3 m/s; the simulated Starbug touched at 0.47 m/s
  // with its 8 N approach). Within dock_final_range_m a governor caps the surge force so
  // that the closing speed (the range's rate, from the tracker's estimates) stays at
  // dock_contact_speed_m_s (0: off): a PI law, dock_speed_gain_n_per_m N per m/s of speed
  // error, integral time 4 s. A speed, not a force: a fixed small force also makes no
  // headway when a cross current makes the vehicle crab (tried: 2.5 N in scenario D stalled
  // 0.35 m from the board). The cap may go negative (braking). Blind, the cap stays where it
  // was last seen, floored at docked.press_surge_n.
  double dock_final_range_m = 2.5;
  double dock_contact_speed_m_s = 0.25;
  double dock_speed_gain_n_per_m = 40.0;
  // DOCK only, within dock_final_range_m: the cross current's sway force, learnt by
  // integrating the vehicle's drift across the line of sight (-range x its turn rate, m/s)
  // with this gain (N per m/s, per s; 0: off), added to the sway PID's force and kept blind
  // and while DOCKED. Only there: farther out the line of sight also turns while the vehicle
  // centres itself, which this would learn as a current (tried on the whole approach:
  // scenario C, in still water, slid 0.2-0.8 m along the board while DOCKED).
  double dock_current_gain_n_per_m = 8.0;
  // DOCK only, blind: steer at the current observer's dead-reckoned target and sway with the
  // estimated current's feed-forward instead of the line of sight's last rate and the learnt
  // force (controller.current; used only once the current's sigma is small). Off: on
  // scenario D it was no better (docs/measurements.md, The water current).
  bool dock_blind_use_current = false;
  // On the target's axis (the line through the target centre along its face normal): with
  // the tracker's face normal known to within this (rad, 1 sigma; 0: off), the sway loop
  // regulates the vehicle's offset from that axis instead of the target's offset from the
  // vehicle's x axis (which the yaw already nulls), so the stand-off holds the viewing
  // angle and the dock arrives square to the board. Full weight at half the sigma, none at
  // the sigma, ramped in time (no kick when the tracker's orientation firms up); the yaw
  // keeps the target centred throughout. Without it a cross current carried the vehicle
  // round the target at constant range until the view was too steep to see the patterns
  // (scenario-family standoff: 9 of 16 seeds).
  double axis_sigma_rad = 0.1;
  // The axis offset's integral gain (N per m s): the steady force a cross current needs
  // (the sway loop alone leaves F / kp, 0.9 m at 0.2 m/s on the Starbug). Bounded by the
  // sway PID's limits; only while the axis weighs fully.
  double axis_ki_n_per_m_s = 2.0;
  // The axis law while docking too (standoff_m 0). Off by default: on scenario D (0.2 m/s
  // cross current) it docked seed 3 0.151 m off the centre against 0.079 m on the
  // line-of-sight law; the unit plant docks from 30 degrees off the axis 9 degrees off
  // square with it, 30 without.
  bool axis_in_dock = false;
};

struct DockedConfig {
  int collision_threshold_adc = 300;  // contact when the ADC value exceeds this (paper: 300)
  // kPress by default: a dock is a state to maintain, not an event. With zero thrust the
  // bumper's spring pushes the vehicle back off the board and any current carries it away
  // while the state still reads DOCKED (measured on the simulator: 0.3 m after scenario C,
  // 3.3 m in murky water with a current).
  DockedAction action = DockedAction::kPress;
  // kPress: the forward force (N, > 0) that keeps the bumper compressed. Small: it must beat
  // the bumper's spring (0.9 N at full travel on the simulated Starbug), and any heading
  // error to the board's normal turns a part of it into a push along the board (the contact
  // has no friction in the simulator): on scenario C the nose slid 0.14 m in 10 s at 3 N;
  // at 1.5 N, 0.04-0.14 m over the three seeds (1 N, no better, leaves little margin over
  // the spring: the unit tests' plant bounced off and lost the contact).
  double press_surge_n = 1.5;
  // kPress: with the board's normal known from the approach (home.axis_sigma_rad), the
  // heading is held square to the board and the press pushes along its normal, and the
  // along-board force that held the vehicle on the axis in the last stretch is kept: with
  // the heading held as it was at contact the press times the heading error slid the nose
  // along the frictionless board (scenario C: 0.04-0.16 m in 10 s). False: the heading as
  // at contact, sway the current's learnt force (the earlier law).
  bool square_to_board = true;
  // kPress: contact (ADC above the threshold) absent for longer than this (s) ends the dock:
  // the vehicle backs off (backoff_surge_n for backoff_s) in LOST and re-approaches when it
  // sees the target again. Long enough to ride out a bounce off the board.
  double contact_loss_s = 2.0;
  double backoff_surge_n = 10.0;  // reverse force for kBackOff and after a lost contact (N, > 0)
  double backoff_s = 3.0;
};

struct LostConfig {
  double timeout_s = 10.0;  // hold this long after the target is lost, then SEARCH
  // With the current observer's dead-reckoned target (its position sigma at most
  // max_position_sigma_m), LOST steers back to it instead of drifting: heading at it, over
  // the ground at return_gain_per_s x (range - return_range_m), at most return_speed_m_s,
  // the current's drag cancelled by surge and sway (crabbing into it). return_range_m is
  // where the camera sees the whole target again (the blind range is ~1.1 m on the simulated
  // Starbug). return_speed_m_s 0: hold heading and depth only, as before.
  double return_range_m = 2.0;
  double return_speed_m_s = 0.3;
  double return_gain_per_s = 0.3;
  double max_position_sigma_m = 2.0;
};

struct SafeConfig {
  double surface_heave_n = 20.0;  // up-thrust (N, > 0) when SAFE means surface
};

struct DepthLimits {
  double min_depth_m = 0.3;  // depth demands are clamped to [min, max]
  double max_depth_m = 10.0;
  double ascend_heave_n = 20.0;  // up-thrust (N, > 0) while over the failsafe depth limit
};

PidConfig defaultYawPid();
PidConfig defaultDepthPid();
PidConfig defaultSurgePid();
PidConfig defaultSwayPid();

struct ControllerConfig {
  double period_s = 0.05;  // nominal step period (20 Hz): dt of the first step
  double max_dt_s = 0.5;   // a longer gap between steps is integrated as this much
  TargetConfig target;
  SearchConfig search;
  AlignConfig align;
  HomeConfig home;
  DockedConfig docked;
  LostConfig lost;
  SafeConfig safe;
  DepthLimits depth;
  CurrentObserverConfig current;  // the water current's observer and its vehicle model
  // yaw: rad -> N m (must have wrap_angle); depth: m -> N (heave, + down); surge: range
  // error m -> N; sway: lateral offset m -> N. The defaults were tuned on the tests' plant
  // (a 30 kg vehicle with linear drag, see tests/unit/control/plant.hpp): a starting point,
  // not a vehicle's tuning.
  PidConfig yaw_pid = defaultYawPid();
  PidConfig depth_pid = defaultDepthPid();
  PidConfig surge_pid = defaultSurgePid();
  PidConfig sway_pid = defaultSwayPid();
  AllocationConfig allocation;
  FailsafeConfig failsafe;  // also says what SAFE does (stop or surface) for each cause

  // The first problem found, naming its field as the YAML file spells it
  // ("search.depths_m[2]: must be within depth.min_depth_m..depth.max_depth_m (0.3..10), got
  // 12"). Includes the allocation (which must be able to command surge, heave and yaw).
  [[nodiscard]] Status validate() const;
};

}  // namespace ssl::control
