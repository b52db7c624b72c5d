#include "vantage/runtime/session.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "vantage/core/error.h"
#include "vantage/core/hash.h"

namespace vantage {

bool SessionOptions::isValid(std::string* error) const {
  std::string why;
  if (!robot.isValid(&why)) {
    if (error) *error = "robot: " + why;
    return false;
  }
  if (policy == Policy::kFrontierClusters && !frontier.isValid(&why)) {
    if (error) *error = "frontier: " + why;
    return false;
  }
  if (!expected_time.isValid(&why)) {
    if (error) *error = why;
    return false;
  }
  if (give_up_after < 1 || give_up_after > 255) {
    if (error)
      *error = "give_up_after " + std::to_string(give_up_after) + ": expected 1 to 255 views";
    return false;
  }
  if (error) error->clear();
  return true;
}

nlohmann::json planToJson(const Plan& p, const SearchSession& s) {
  nlohmann::json j = planToJson(p);
  j["prior"] = s.prior().source;
  return j;
}

std::string bundleIdentity(const Bundle& b) { return sha256File(b.dir / bundle::files::kManifest); }

SearchSession::SearchSession(const Bundle& b, SessionOptions options)
    : b_(&b), options_(std::move(options)), state_(b) {
  std::string why;
  if (!options_.isValid(&why))
    throw Error(why, why.rfind("give_up_after", 0) == 0 ? std::vector<std::string>{"give_up_after"}
                                                        : std::vector<std::string>{});
  if (options_.prior.mass.empty()) {
    prior_ = bundlePrior(b);
  } else {
    why = checkPrior(b, options_.prior.mass);
    if (!why.empty()) throw Error("prior " + why, {"prior"});
    prior_ = options_.prior;
  }
}

const ExpectedTimePlanner& SearchSession::expectedTimePlanner() const {
  if (!planner_)
    planner_ = std::make_shared<const ExpectedTimePlanner>(*b_, prior_.mass, options_.robot,
                                                           options_.expected_time);
  return *planner_;
}

Plan SearchSession::nextExpectedTime(const Pose2& robot) const {
  const TravelTimes tt = travelTimes(*b_, robot);
  const DecideOptions d = decideOptions();
  const ExpectedTimePlan e = expectedTimePlanner().plan(state_, tt, robot, d, last_sequence_);
  Plan p;
  p.policy = Policy::kExpectedTime;
  p.decision = e.decision;
  p.sequence = e.sequence;
  p.expected_time_s = e.expected_time_s;
  p.fallback = e.fallback;
  p.explored_m2 = state_.prevAreaM2();
  p.total_m2 = state_.totalAreaM2();
  fillPath(*b_, tt, &p);
  last_sequence_ = e.sequence;
  return p;
}

DecideOptions SearchSession::decideOptions() const {
  DecideOptions d;
  d.blacklist = excluded();
  d.camera_tilt_rad = camera_tilt_rad_;
  d.region = region_;
  d.frontier = options_.frontier;
  return d;
}

std::vector<int64_t> SearchSession::excluded() const {
  std::vector<int64_t> v = failed_;
  v.insert(v.end(), views_.begin(), views_.end());
  return v;
}

Plan SearchSession::next(const Pose2& robot, Policy policy) const {
  if (policy == Policy::kExpectedTime) return nextExpectedTime(robot);
  return nextView(*b_, state_, robot, policy, options_.robot, decideOptions());
}

Plan SearchSession::plan(const Pose2& robot, Policy policy) const {
  const Plan p = next(robot, policy);
  refuseBoxedIn(*b_, state_, robot, p);
  return p;
}

void SearchSession::checkCell(int32_t cell) const {
  if (cell < 0 || cell >= b_->cells())
    throw Error("container cell " + std::to_string(cell) + " is not a cell of " + b_->dir.string() +
                " (0 to " + std::to_string(b_->cells() - 1) + ")");
}

int64_t SearchSession::explore(const std::vector<int32_t>& cells) {
  for (const int32_t c : cells) checkCell(c);
  int64_t n = 0;
  for (const int32_t c : cells) n += state_.explore(c);
  return n;
}

ViewTaken SearchSession::taken(int64_t viewpoint, const std::vector<int32_t>& seen) {
  b_->checkViewpoint(viewpoint);
  for (const int32_t c : seen) checkCell(c);
  ViewTaken t;
  t.viewpoint = viewpoint;
  for (const int32_t c : seen)
    if (state_.explore(c)) t.new_cells.push_back(c);
  views_.push_back(viewpoint);
  camera_tilt_rad_ = b_->viewTilt(viewpoint);
  // What V promised from here and the sensor did not deliver.
  t.given_up = giveUpMissed(*b_, &state_, viewpoint, &misses_, options_.give_up_after);
  given_up_.insert(given_up_.end(), t.given_up.begin(), t.given_up.end());
  return t;
}

ViewTaken SearchSession::taken(int64_t viewpoint) {
  b_->checkViewpoint(viewpoint);
  const std::vector<int32_t> row = b_->visibility().row(viewpoint);
  return taken(viewpoint, row);
}

void SearchSession::blacklist(int64_t viewpoint) {
  if (viewpoint < 0 || viewpoint >= b_->viewpoints())
    throw Error("blacklist " + std::to_string(viewpoint) + ": not a viewpoint of " +
                    b_->dir.string() + " (0 to " + std::to_string(b_->viewpoints() - 1) + ")",
                {"blacklist"});
  if (std::find(failed_.begin(), failed_.end(), viewpoint) == failed_.end())
    failed_.push_back(viewpoint);
}

void SearchSession::setCameraTilt(double tilt_rad) {
  const double deg = tilt_rad * 180.0 / M_PI;
  if (!std::isfinite(tilt_rad) || std::abs(deg) > 90)
    throw Error("camera_tilt_deg " + std::to_string(deg) + ": must be in [-90, 90] degrees",
                {"camera_tilt_deg"});
  camera_tilt_rad_ = tilt_rad;
}

void SearchSession::setRegion(std::vector<std::array<double, 2>> region) {
  if (!region.empty() && region.size() < 3)
    throw Error("region: " + std::to_string(region.size()) +
                    " corners; at least 3 are needed (X,Y;X,Y;X,Y)",
                {"region"});
  for (const auto& xy : region)
    if (!std::isfinite(xy[0]) || !std::isfinite(xy[1]))
      throw Error("region: a corner is not finite; give metres X,Y;X,Y;X,Y", {"region"});
  region_ = std::move(region);
}

void SearchSession::setExploredMask(const std::vector<uint8_t>& mask) {
  state_.setExploredMask(mask);
}

void SearchSession::reset() {
  state_ = SearchState(*b_);
  misses_.clear();
  views_.clear();
  failed_.clear();
  given_up_.clear();
  camera_tilt_rad_ = 0;
  last_sequence_.clear();
}

double SearchSession::coverage() const {
  return state_.totalAreaM2() > 0 ? state_.prevAreaM2() / state_.totalAreaM2() : 0.0;
}

SessionState SearchSession::state() const {
  SessionState st;
  st.bundle_manifest_sha256 = bundleIdentity(*b_);
  st.cells = b_->cells();
  st.viewpoints = b_->viewpoints();
  for (int64_t c = 0; c < b_->cells(); ++c)
    if (state_.explored(c)) st.explored.push_back(static_cast<int32_t>(c));
  for (size_t c = 0; c < misses_.size(); ++c)
    if (misses_[c]) st.misses.push_back({static_cast<int32_t>(c), misses_[c]});
  st.views = views_;
  st.failed = failed_;
  st.given_up = given_up_;
  st.camera_tilt_rad = camera_tilt_rad_;
  st.region = region_;
  return st;
}

namespace {

/// Every index of `values` in [0, n), or an error naming `what`.
template <typename T>
void checkIndices(const std::vector<T>& values, int64_t n, const char* what) {
  for (const T v : values)
    if (v < 0 || v >= n)
      throw Error("session state: " + std::string(what) + " " + std::to_string(v) +
                  " is out of range (0 to " + std::to_string(n - 1) + ")");
}

}  // namespace

void SearchSession::restore(const SessionState& st) {
  if (st.bundle_manifest_sha256 != bundleIdentity(*b_) || st.cells != b_->cells() ||
      st.viewpoints != b_->viewpoints())
    throw Error("session state is of another bundle (manifest sha256 " +
                printable(st.bundle_manifest_sha256, 64) + ", not " + b_->dir.string() +
                "'s): start a new search");
  checkIndices(st.explored, st.cells, "explored cell");
  checkIndices(st.given_up, st.cells, "given-up cell");
  checkIndices(st.views, st.viewpoints, "view");
  checkIndices(st.failed, st.viewpoints, "failed viewpoint");
  std::vector<uint8_t> misses(static_cast<size_t>(st.cells), 0);
  for (const auto& [cell, count] : st.misses) {
    if (cell < 0 || cell >= st.cells)
      throw Error("session state: missed cell " + std::to_string(cell) + " is out of range (0 to " +
                  std::to_string(st.cells - 1) + ")");
    if (count < 1 || count > 255)
      throw Error("session state: a miss count of " + std::to_string(count) + " (1 to 255)");
    misses[static_cast<size_t>(cell)] = static_cast<uint8_t>(count);
  }
  std::vector<uint8_t> mask(static_cast<size_t>(st.cells), 0);
  for (const int32_t c : st.explored) mask[static_cast<size_t>(c)] = 1;
  SearchSession s(*b_, options_);  // checked in full before this session changes
  s.setCameraTilt(st.camera_tilt_rad);
  s.setRegion(st.region);
  s.state_.setExploredMask(mask);
  s.misses_ = std::move(misses);
  s.views_ = st.views;
  s.failed_ = st.failed;
  s.given_up_ = st.given_up;
  s.planner_ = planner_;  // the same bundle, prior and robot: the key views stay valid
  *this = std::move(s);
}

std::string SessionState::toJson() const {
  nlohmann::json j = {{"format", "vantage-session"},
                      {"version", 1},
                      {"bundle_manifest_sha256", bundle_manifest_sha256},
                      {"cells", cells},
                      {"viewpoints", viewpoints},
                      {"explored", explored},
                      {"misses", misses},
                      {"views", views},
                      {"failed", failed},
                      {"given_up", given_up},
                      {"camera_tilt_rad", camera_tilt_rad},
                      {"region", region}};
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

SessionState SessionState::fromJson(const std::string& text) {
  SessionState st;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    if (!j.is_object() || j.value("format", "") != "vantage-session")
      throw Error("not a vantage session state (no \"format\": \"vantage-session\")");
    if (j.at("version").get<int>() != 1)
      throw Error("session state version " + j.at("version").dump() + ": this vantage reads 1");
    st.bundle_manifest_sha256 = j.at("bundle_manifest_sha256").get<std::string>();
    st.cells = j.at("cells").get<int64_t>();
    st.viewpoints = j.at("viewpoints").get<int64_t>();
    st.explored = j.at("explored").get<std::vector<int32_t>>();
    st.misses = j.at("misses").get<std::vector<std::array<int32_t, 2>>>();
    st.views = j.at("views").get<std::vector<int64_t>>();
    st.failed = j.at("failed").get<std::vector<int64_t>>();
    st.given_up = j.at("given_up").get<std::vector<int32_t>>();
    st.camera_tilt_rad = j.at("camera_tilt_rad").get<double>();
    st.region = j.at("region").get<std::vector<std::array<double, 2>>>();
  } catch (const nlohmann::json::exception&) {
    // The library's text (json.exception...) is not for the user.
    throw Error(
        "session state: not valid JSON with the keys a session writes (start a new "
        "search, or restore a file SearchSession::state() wrote)");
  }
  return st;
}

}  // namespace vantage
