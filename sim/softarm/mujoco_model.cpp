#include "sim/softarm/mujoco_model.hpp"

#include <mujoco/mujoco.h>

#include <cstring>
#include <mutex>

namespace sb::sim {

namespace {

void throw_error(const char* message) {
  throw MujocoError(std::string("MuJoCo error: ") + message);
}

void throw_warning(const char* message) {
  throw MujocoError(std::string("MuJoCo warning: ") + message);
}

// The XML parser and compiler of 2.2.2 keep global state (the last loaded model for
// mj_saveLastXML); compile one model at a time.
std::mutex& compile_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = throw_error;
    mju_user_warning = throw_warning;
  });
}

void MjModelDeleter::operator()(mjModel_* m) const { mj_deleteModel(m); }
void MjDataDeleter::operator()(mjData_* d) const { mj_deleteData(d); }

MjModelPtr load_mjcf_string(const std::string& xml, const std::string& name) {
  install_mujoco_handlers();
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  struct VfsCleanup {
    mjVFS* vfs;
    ~VfsCleanup() { mj_deleteVFS(vfs); }
  } cleanup{vfs.get()};
  if (mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(xml.size())) != 0) {
    throw MujocoError("MuJoCo: cannot place '" + name + "' in the virtual file system");
  }
  const int index = mj_findFileVFS(vfs.get(), name.c_str());
  if (index < 0) throw MujocoError("MuJoCo: '" + name + "' missing from the virtual file system");
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());

  char error[1024] = "";
  mjModel* model = nullptr;
  {
    const std::lock_guard<std::mutex> lock(compile_mutex());
    model = mj_loadXML(name.c_str(), vfs.get(), error, sizeof(error));
  }
  if (model == nullptr) throw MujocoError("MuJoCo could not load '" + name + "': " + error);
  MjModelPtr owned(model);
  if (error[0] != '\0') throw MujocoError("MuJoCo warning loading '" + name + "': " + error);
  return owned;
}

MjModelPtr copy_model(const mjModel_& model) {
  install_mujoco_handlers();
  mjModel* copy = mj_copyModel(nullptr, &model);
  if (copy == nullptr) throw MujocoError("MuJoCo: mj_copyModel failed");
  return MjModelPtr(copy);
}

MjDataPtr make_data(const mjModel_& model) {
  install_mujoco_handlers();
  mjData* data = mj_makeData(&model);
  if (data == nullptr) throw MujocoError("MuJoCo: mj_makeData failed");
  return MjDataPtr(data);
}

std::vector<double> move_damping_into_mass_matrix(mjModel_& model) {
  std::vector<double> damping(model.dof_damping, model.dof_damping + model.nv);
  for (int i = 0; i < model.nv; ++i) {
    model.dof_armature[i] += model.opt.timestep * model.dof_damping[i];
    model.dof_damping[i] = 0.0;
  }
  return damping;
}

}  // namespace sb::sim
