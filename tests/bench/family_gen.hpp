#pragma once
/// @file family_gen.hpp
/// The scenario families of ../shared/maps/README.md, generated deterministically for any
/// seed (the shared *-s1 files are one draw of the same recipes, from another generator), plus
/// scale-200000: scale-20000's recipe with ten times the circles and radii / sqrt(10), so the
/// covered fraction of the square stays the same (~0.3), at the wire limit of 200,000 circles.
///
/// | family       | circles | radius                       | queries                          |
/// |--------------|---------|------------------------------|----------------------------------|
/// | paper-200    | 200     | U[0.010, 0.035)              | (0,0)->(1,1), 20 random pairs    |
/// | paper-2000   | 2000    | U[0.003, 0.011)              | same                             |
/// | scale-20000  | 20000   | U[0.001, 0.0035)             | same                             |
/// | scale-200000 | 200000  | U[0.001, 0.0035) / sqrt(10)  | same                             |
/// | narrow       | 5 walls at x = k/6 of r = 0.02 circles spaced <= 0.012, one gap of width
/// |              | 0.011 each, centred at U[0.1, 0.9); wall ends centred on the sides       |
/// |              | query (0.02,0.5)->(0.98,0.5)                                            |
/// | enclosed     | paper-200 plus a quarter ring (19 circles r 0.012, radius 0.08 round (1,1))
/// |              | and a full ring (53 circles r 0.012, radius 0.06 round P ~ U[0.2,0.8)^2)|
/// |              | q0 (0,0)->(1,1) and q1 (0,0)->P are unsolvable; 20 random pairs follow  |
///
/// Bounds [0,1]^2, robot_radius 0; random circle centres uniform in [r, 1-r]^2; random pairs
/// are at least 0.5 apart; no random circle comes within 0.02 of a query endpoint (the
/// endpoints are drawn first, then circles too close to any endpoint are redrawn). In
/// enclosed, random endpoints also keep 0.02 clear of the two rings and out of their
/// interiors.
/// Random numbers: SplitMix64 seeded by a hash of the family name and the seed, converted
/// to doubles by the top 53 bits, so every platform draws the same maps.

#include <string>
#include <vector>

#include "hppm/common/map.hpp"

namespace hppm::bench {

/// One generated instance: map and queries.
struct GeneratedFamily {
  std::string family;  ///< e.g. "paper-200"
  unsigned seed = 1;
  common::Map map;  ///< map.name = family + "-g" + seed, e.g. "paper-200-g3"
  std::vector<common::Query> queries;
};

/// The generated family names, in table order.
const std::vector<std::string>& generatedFamilyNames();

/// Generates one instance. Throws std::invalid_argument for an unknown family name.
GeneratedFamily generateFamily(const std::string& family, unsigned seed);

/// Version of the recipes above; part of every cache key (bump when a recipe changes).
inline constexpr int kFamilyGeneratorVersion = 1;

}  // namespace hppm::bench
