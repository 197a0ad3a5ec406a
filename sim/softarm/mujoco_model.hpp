// RAII ownership of MuJoCo 2.2.2 models and data, loading from an XML string.
//
// MuJoCo 2.2.2 has no load-from-string call: the text goes into a heap-allocated virtual file
// system (mjVFS is about 2 MB) and mj_loadXML reads it from there. MuJoCo's default error handler
// waits on stdin and exits; the first use of this file installs error and warning handlers that
// throw sb::sim::MujocoError instead (once, thread-safe), so a bad model or an unstable
// simulation surfaces as an exception and tests treat any engine warning as a failure.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

struct mjModel_;
struct mjData_;

namespace sb::sim {

// An error or warning raised by MuJoCo (invalid model, unstable simulation, ...).
class MujocoError : public std::runtime_error {
 public:
  explicit MujocoError(const std::string& message) : std::runtime_error(message) {}
};

// Installs the throwing handlers; called by every function below, harmless to call again.
void install_mujoco_handlers();

struct MjModelDeleter {
  void operator()(mjModel_* m) const;
};
struct MjDataDeleter {
  void operator()(mjData_* d) const;
};
using MjModelPtr = std::unique_ptr<mjModel_, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData_, MjDataDeleter>;

// Compiles an MJCF document held in memory. Throws MujocoError with the compiler's message (which
// names the element and line of `xml`). `name` is the file name MuJoCo sees in messages.
MjModelPtr load_mjcf_string(const std::string& xml, const std::string& name = "model.xml");

// A deep copy of a compiled model (mj_copyModel), to vary parameters per instance without
// compiling again.
MjModelPtr copy_model(const mjModel_& model);

// Fresh data for a model (mj_makeData), at the model's reference configuration.
MjDataPtr make_data(const mjModel_& model);

// Moves every dof's damping D into its armature as h D (h the model's timestep) and returns D. The
// mass matrix MuJoCo then builds is M + h D, the matrix its Euler step factorises a second time for
// implicit damping, so one factorisation a step does. The caller must add the damping force -D qdot
// to qfrc_passive between mj_step1 and mj_step2 (where MuJoCo's dampers add it) for the same step;
// with no armature of the model's own it is the same bit for bit. Only for models without
// constraints: the constraint solver must see M itself.
std::vector<double> move_damping_into_mass_matrix(mjModel_& model);

}  // namespace sb::sim
