// The command line's own helpers (commands.h): arguments parsed from text, progress lines, and
// library errors in this command line's words.
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "vantage/config/semantics.h"
#include "vantage/core/error.h"
#include "vantage/core/hash.h"
#include "vantage/runtime/bundle.h"

namespace vantage::cli {

namespace {
std::vector<std::string> g_command_line;

/// Comma-separated finite numbers ("1,2.5,-3"); false on anything else (a trailing comma too).
bool parseNumberList(const std::string& text, std::vector<double>* v) {
  std::stringstream ss(text);
  std::string item;
  if (text.empty() || text.back() == ',') return false;
  while (std::getline(ss, item, ',')) {
    // Decimal numbers only: strtod's hex floats (0x1), leading blanks and "inf" are no pose.
    if (item.empty() || item.find_first_not_of("0123456789+-.eE") != std::string::npos)
      return false;
    try {
      size_t used = 0;
      v->push_back(std::stod(item, &used));
      if (used != item.size() || !std::isfinite(v->back())) return false;
    } catch (const std::exception&) {
      return false;
    }
  }
  return true;
}

}  // namespace

const std::vector<std::string>& commandLine() { return g_command_line; }

CLI::Validator seedValidator() {
  return CLI::Validator(
      [](std::string& v) {
        const std::string max = "18446744073709551615";  // 2^64 − 1
        const bool digits = !v.empty() && v.find_first_not_of("0123456789") == std::string::npos;
        const std::string trimmed =
            digits ? v.substr(std::min(v.find_first_not_of('0'), v.size() - 1)) : v;
        if (!digits || trimmed.size() > max.size() ||
            (trimmed.size() == max.size() && trimmed > max))
          return std::string("must be a whole number 0 to 18446744073709551615");
        return std::string();
      },
      "SEED");
}

CLI::Validator folderValidator() {
  return CLI::Validator(
      [](std::string& v) {
        std::error_code ec;
        if (v.empty()) return std::string("needs a folder, got ''");
        if (!std::filesystem::exists(v, ec)) return "'" + v + "' does not exist";
        if (!std::filesystem::is_directory(v, ec)) return "'" + v + "' is not a folder";
        return std::string();
      },
      "DIR");
}

nlohmann::json outputRecord() {
  return {
      {"vantage_version", VANTAGE_VERSION}, {"command", commandLine()}, {"created_utc", utcNow()}};
}

Pose2 parsePoseArg(const std::string& text, const std::string& flag, bool yaw_optional) {
  std::vector<double> v;
  const bool ok = parseNumberList(text, &v);
  if (!ok || v.size() > 3 || v.size() < (yaw_optional ? 2u : 3u))
    throw Error(flag + " '" + text + "': expected " + (yaw_optional ? "X,Y or " : "") +
                "X,Y,YAW (metres, metres, radians)");
  // Any yaw is an angle, but one beyond a few turns is a mistake (and loses its precision).
  if (v.size() == 3 && !(std::abs(v[2]) <= 100))
    throw Error(flag + " '" + text + "': YAW must be in radians, within ±100");
  return Pose2{v[0], v[1], v.size() == 3 ? v[2] : 0.0};
}

std::vector<std::array<double, 2>> parsePolygonArg(const std::string& text,
                                                   const std::string& flag) {
  const std::string expected =
      flag + " '" + text + "': expected X,Y;X,Y;X,Y (at least 3 corners, metres)";
  std::vector<std::array<double, 2>> poly;
  if (text.empty() || text.back() == ';') throw Error(expected);
  std::stringstream ss(text);
  std::string corner;
  while (std::getline(ss, corner, ';')) {
    std::vector<double> v;
    if (!parseNumberList(corner, &v) || v.size() != 2) throw Error(expected);
    poly.push_back({v[0], v[1]});
  }
  return poly;
}

Aabb parseBounds(const std::string& text) {
  std::vector<double> v;
  const bool ok = parseNumberList(text, &v);
  if (!ok || v.size() != 6 || !(v[0] < v[3] && v[1] < v[4] && v[2] < v[5]))
    throw Error("--bounds '" + text +
                "': expected XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX in metres, each minimum below its "
                "maximum");
  Aabb b;
  b.min = Eigen::Vector3d(v[0], v[1], v[2]);
  b.max = Eigen::Vector3d(v[3], v[4], v[5]);
  return b;
}

void setCommandLine(int argc, char** argv) { g_command_line.assign(argv, argv + argc); }

ProgressFn progressPrinter(bool quiet) {
  if (quiet) return {};
  return [last_phase = std::string(), last_decile = -1](std::string_view phase, double f) mutable {
    const int decile = static_cast<int>(f * 10);
    if (phase == last_phase && decile == last_decile) return;
    if (phase != last_phase || decile != last_decile) {
      std::cerr << "[vantage] " << phase << " " << static_cast<int>(f * 100) << "%\n";
    }
    last_phase = std::string(phase);
    last_decile = decile;
  };
}

namespace {

/// The flag of each option field the library's messages may name (vantage/core/error.h).
struct FlagOf {
  const char* field;
  const char* flag;
  bool boolean;  ///< a switch ("set overwrite" → "pass --force")
};
constexpr FlagOf kFlags[] = {
    {"overwrite", "--force", true},
    {"device_memory_mb", "--device-memory-mb", false},
    {"viewpoint_stride_m", "--viewpoint-stride", false},
    {"backend", "--backend", false},
    {"model_path", "--model-path", false},
    {"strict", "--strict", true},
    {"bounds", "--bounds", false},
    {"resolution_m", "--resolution", false},
    {"expected_resolution_m", "bake.resolution_m (in --config)", false},
    {"height_tolerance_m", "--tolerance", false},
    {"min_points_per_cell", "--min-points", false},
    {"robot_profile", "--robot", false},
    {"blacklist", "--blacklist", false},
    {"camera_tilt_deg", "--camera-tilt", false},
    {"region", "--region", false},
    {"pose", "--pose", false},
    {"max_incidence_deg", "--max-incidence", false},
    {"tilt_deg", "--tilt", false},
    {"prior", "--prior", false},
    {"max_dt_s", "--max-dt", false},
    {"units_per_m", "--depth-scale", false},
    {"every", "--every", false},
};

/// Replaces `from` where it stands as a whole word.
void replaceAll(std::string* s, const std::string& from, const std::string& to) {
  auto word = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  };
  for (size_t at = s->find(from); at != std::string::npos;) {
    const size_t end = at + from.size();
    if ((at > 0 && word((*s)[at - 1])) ||
        (end < s->size() && word(from.back()) && word((*s)[end]))) {
      at = s->find(from, end);
      continue;
    }
    s->replace(at, from.size(), to);
    at = s->find(from, at + to.size());
  }
}

}  // namespace

std::string forCommandLine(const Error& e) {
  // One line, and nothing a file put into the message (an escape sequence, a bell, a stray
  // byte) reaches the terminal as it is.
  std::string m = printable(e.what(), 4000);
  for (const std::string& field : e.options())
    for (const auto& f : kFlags) {
      if (field != f.field) continue;
      if (f.boolean) {
        replaceAll(&m, "set " + field, std::string("pass ") + f.flag);
      } else {
        replaceAll(&m, "set " + field + " to ", std::string("use ") + f.flag + " ");
      }
      replaceAll(&m, field, f.flag);
    }
  return m;
}

void addPriorOptions(CLI::App* c, PriorArgs* a) {
  c->add_option("--object", a->object,
                "plan and measure for this object: its weights per container class in "
                "--semantics (default: the bundle's prior, uniform unless baked --object)");
  c->add_option("--prior", a->prior,
                "prior over container cells: .npy float32/float64, one weight per cell");
  c->add_option("--semantics", a->semantics,
                "semantics.yaml for --object (default maps/semantics.yaml)");
}

Prior priorFor(const Bundle& b, const PriorArgs& a) {
  if (!a.object.empty() && !a.prior.empty())
    throw Error("--object and --prior both give the prior; give one");
  if (!a.prior.empty()) return readPrior(b, a.prior);
  if (a.object.empty()) return Prior{{}, nullptr};
  const std::string path =
      a.semantics.empty()
          ? (std::filesystem::path(VANTAGE_SOURCE_DIR) / "maps" / "semantics.yaml").string()
          : a.semantics;
  const Semantics sem = config::readSemantics(path);
  const auto w = sem.object_weights.find(a.object);
  if (w == sem.object_weights.end()) {
    std::string names;
    for (const auto& [o, _] : sem.object_weights) names += (names.empty() ? "" : ", ") + o;
    throw Error("--object " + a.object + ": not an object of " + path + " (" + names + ")");
  }
  Prior p = objectPrior(b, a.object, w->second);
  p.source["semantics"] = path;
  p.source["semantics_sha256"] = sha256File(path);
  return p;
}

}  // namespace vantage::cli
