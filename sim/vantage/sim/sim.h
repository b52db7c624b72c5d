#pragma once
// The search simulator: whole episodes over a bundle with an ideal or a rendered sensor, and
// their plots.
#include <functional>
#include <string>
#include <vector>

#include "vantage/runtime/session.h"

namespace vantage::sim {

struct Step {
  double x_m, y_m, yaw_rad, t_s, coverage;  ///< pose reached, time, explored fraction after it
  std::vector<int32_t> path;                ///< grid cells driven to reach it
  int64_t viewpoint = -1;                   ///< the view taken there
};

struct Episode {
  std::string policy;
  Pose2 start;
  std::vector<Step> steps;
  double time_s = 0, path_m = 0, coverage = 0;
  std::vector<double> first_seen_s;  ///< per container cell: when it was first seen (inf: never)
  int64_t given_up = 0;  ///< cells V promised but the sensor missed from give_up_after views
  std::string end_reason;
};

/// What a view shows: the container cells seen from viewpoint v.
using Sensor = std::function<std::vector<int32_t>(int64_t viewpoint)>;
/// Asked after each view (the viewpoint just taken): a reason to end the search there (e.g. the
/// object was recognised), or "" to go on.
using StopFn = std::function<std::string(int64_t viewpoint)>;
/// The ideal sensor: exactly the bake's row of V.
Sensor idealSensor(const Bundle& b);

/// Runs one search from `start` until nothing reachable and not yet visited adds area (by the
/// bake's V, which the policy plans with), or max_steps views. Each view explores what `sensor`
/// reports (the ideal sensor when empty). A real sensor may not deliver what V promised: a
/// visited viewpoint is not chosen again, and a cell that V said `give_up_after` visited views
/// would see but the sensor never did is given up (marked explored so NewA stops counting it,
/// never "seen"), as a robot would stop chasing a cell it cannot make out.
/// `stop`, when given, can end the search after any view.
Episode runEpisode(const Bundle& b, const Pose2& start, Policy policy, const RobotOptions& r,
                   int max_steps = 5000, const Sensor& sensor = {}, int give_up_after = 3,
                   const StopFn& stop = {});
/// runEpisode() with a session's options in full (policy, robot, prior, planner options).
Episode runEpisode(const Bundle& b, const Pose2& start, const SessionOptions& options,
                   int max_steps = 5000, const Sensor& sensor = {}, const StopFn& stop = {});

/// The time to find of an episode under a prior, exact (issue 31): with the object on cell c
/// (probability prior[c]) it is found when c is first seen, so every statistic is over the
/// prior mass, with no placements drawn. Mass the search never saw is apart (unseen_mass).
struct FindStats {
  double expected_s = 0;  ///< E[T] over the mass seen: Σ p·t_first / Σ p
  double median_s = 0, p90_s = 0;
  double found_within_horizon = 0;  ///< share of all the mass seen by horizon_s
  double horizon_s = 600;
  double unseen_mass = 0;  ///< share of the mass never seen (no reachable view sees it, or the
                           ///< search stopped first)
};
/// @param times per container cell its time (inf: never); prior per cell, summing to 1.
FindStats findStats(const std::vector<double>& times, const std::vector<double>& prior,
                    double horizon_s = 600);
/// The clairvoyant bound: per container cell, the earliest any view that sees it can be reached
/// and taken from `start` (+inf where none can). Σ p·T* is a lower bound on any policy's E[T].
std::vector<double> clairvoyantTimes(const Bundle& b, const Pose2& start, const RobotOptions& r);
/// P(found by t) at each of `at` seconds: the prior mass whose time is ≤ t.
std::vector<double> findCurve(const std::vector<double>& times, const std::vector<double>& prior,
                              const std::vector<double>& at);

/// Three start poses far apart on the navigable grid (for worlds without named ones): A the
/// navigable cell nearest the grid's lower-left corner, B the farthest from A by path, C the
/// farthest from both. With `largest_region`, A is the cell nearest that corner within the
/// largest connected navigable region (real maps have islands).
std::vector<std::pair<std::string, Pose2>> farApartStarts(const Bundle& b,
                                                          bool largest_region = false);

/// Paths of episodes over the potential location map (paper Fig. 10), one colour per episode.
void plotPaths(const Bundle& b, const std::vector<const Episode*>& episodes,
               const std::string& title, const std::string& png);

/// What one frame showed over the potential location map: container cells, those explored
/// before, those the frame saw (new ones and seen again), and the robot's pose.
void plotObservation(const Bundle& b, const std::vector<uint8_t>& explored_before,
                     const std::vector<int32_t>& seen, const Pose2& robot, const std::string& title,
                     const std::string& png);
/// Grouped bar chart (paper Fig. 9): groups × series values, with labels.
void plotBars(const std::string& title, const std::vector<std::string>& groups,
              const std::vector<std::string>& series,
              const std::vector<std::vector<double>>& values, const std::string& unit,
              const std::string& png);

}  // namespace vantage::sim
