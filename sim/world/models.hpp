// Reusable object meshes of the procedural worlds, in metres, each standing on z = 0 with its
// front along +x. The same meshes are committed as OBJ files in models/meshes/ for other scenes;
// `write_model_meshes` regenerates them, and a test keeps files and functions equal:
//
//   STATEBENCH_WRITE_MESHES=1 build/tests/statebench_sim_tests --gtest_filter='SimWorldModels.*'
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "sim/world/world.hpp"

namespace sb::sim::models {

// A sedan: 4.5 m long, 1.8 m wide, 1.5 m high, body, cabin and four wheels (r 0.33 m).
Mesh car();
// A park bench: 1.8 m seat at 0.45 m, backrest to 0.85 m, four legs.
Mesh bench();
// A standing person, 1.75 m: legs, torso, arms and head; facing +x.
Mesh pedestrian();
// A tree trunk: 3 m high, radius 0.18 m at the base tapering to 0.12 m.
Mesh tree_trunk();
// A round tree crown of radius 2.5 m centred 2.5 m above z = 0 (put it on a trunk at z = 2.5 m).
Mesh tree_crown();
// A street light: 6 m pole (r 0.08 m), a 1.5 m arm along +x and a lamp head.
Mesh light_pole();

// The names of the committed meshes (file stems in models/meshes/).
const std::vector<std::string>& model_names();
// The mesh called `name`; throws std::invalid_argument for another name.
Mesh model(const std::string& name);
// Writes every model as `dir/NAME.obj` (save_obj).
void write_model_meshes(const std::filesystem::path& dir);

}  // namespace sb::sim::models
