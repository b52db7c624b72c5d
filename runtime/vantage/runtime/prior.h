#pragma once
/// @file prior.h
/// Where the object is believed to be before the search (issue 31): a mass per container cell.
/// Uniform over the container area, by object class from semantics.yaml's weights per container
/// class (the paper's object→container table), or a file of one weight per cell. The prior an
/// expected_time search plans with, and every result's E[T] is over.

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "vantage/runtime/bundle.h"

namespace vantage {

struct Prior {
  std::vector<double> mass;  ///< per container cell, ≥ 0, summing to 1
  /// What it is, for every result: {"kind": "uniform"}, {"kind": "object", "object", "weights"}
  /// or {"kind": "file", "path", "sha256"}.
  nlohmann::json source = {{"kind", "uniform"}};
};

/// Every cell the same mass (uniform over the container area).
/// @throws Error when the bundle has no container cell.
Prior uniformPrior(const Bundle& b);

/// A container class's weight spread evenly over its cells (the weight is the probability that
/// the object is on a container of that class); classes the bundle has no cell of drop out and
/// the rest is renormalised.
/// @throws Error (naming `object`) when no weighted class has a cell in the bundle, or a weight
///         is negative or not finite.
Prior objectPrior(const Bundle& b, const std::string& object,
                  const std::map<std::string, double>& class_weights);

/// One weight per container cell from a .npy file (float32 or float64, shape [cells]), finite
/// and ≥ 0, normalised.
/// @throws Error (naming the file) when it is not such an array, is of another bundle's size, or
///         sums to no positive mass.
Prior readPrior(const Bundle& b, const std::filesystem::path& npy);

/// The prior the bundle was baked for: objectPrior() of the manifest's object with the weights
/// the bake recorded (options.prior_weights), uniform otherwise.
Prior bundlePrior(const Bundle& b);

/// @return "" when `mass` fits the bundle (its cell count, finite, ≥ 0, a positive sum), else
///         what is wrong.
std::string checkPrior(const Bundle& b, const std::vector<double>& mass);

}  // namespace vantage
