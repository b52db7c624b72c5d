#pragma once
/// @file semantics.h
/// What semantics.yaml says (paper §3): the container classes (height band, area range), which
/// containers each object is found on, and containers given by hand. Parsed by the front ends
/// (tools/ reads the YAML); the library takes the struct.

#include <array>
#include <map>
#include <string>
#include <vector>

namespace vantage {

/// Rules of one container class (paper §3: height from the ground, area, clearance).
struct ContainerClass {
  std::string name;
  double min_height_m = 0.6, max_height_m = 0.9;  ///< top-face height band above the floor
  double min_area_m2 = 0.1, max_area_m2 = 10.0;
};

/// A container given by hand (the paper's association was partly manual): a polygon at a height.
struct HandContainer {
  std::string name, cls;
  double height_m = 0.75;
  std::vector<std::array<double, 2>> polygon;  ///< x, y (m), ≥ 3 vertices
};

struct Semantics {
  std::vector<ContainerClass> classes;                      ///< in file order (first match wins)
  std::map<std::string, std::vector<std::string>> objects;  ///< object → container classes
  /// object → container class → weight: how likely the object is on a container of that class
  /// (the paper's object→container table; relative, normalised where used). An object given as a
  /// list of classes weighs each the same.
  std::map<std::string, std::map<std::string, double>> object_weights;
  std::vector<HandContainer> hand_containers;
  double clearance_m = 0.30;          ///< free space needed above a surface cell
  double max_object_height_m = 0.25;  ///< objects up to this tall standing on a surface do not
                                      ///< hide its cells
  /// @param[out] error what is wrong. @return whether the semantics are consistent.
  bool isValid(std::string* error) const;
};

}  // namespace vantage
