// The uneven ground of a procedural world: smooth seeded value noise on a height-field grid.
#pragma once

#include "core/random/stream.hpp"
#include "sim/world/height_field.hpp"
#include "sim/world/procedural.hpp"

namespace sb::sim {

// A height field covering [x_min_m, x_max_m] x [y_min_m, y_max_m] with spacing params.cell_m.
// Heights are value noise (random lattice values, quintic fade) of three octaves with wavelengths
// wavelength_m, /2, /4 and weights 1, 1/2, 1/4, scaled so that |z| <= amplitude_m. All heights 0
// when amplitude_m is 0. Only `rng` is drawn from.
HeightField make_ground(const GroundParams& params, double x_min_m, double y_min_m, double x_max_m,
                        double y_max_m, RandomStream rng);

}  // namespace sb::sim
