// `statebench train arm-classifier` and `statebench train arm-load`: the soft-arm networks
// trained from arm logs on disk (docs/arm-log.md), simulated by `statebench generate` or recorded
// on a real rig, through the same estimator calls the softarm runner makes on simulated sweeps.
//
// The data folder DIR holds (tools/generate/arm_dataset.hpp)
//   calibration/<C>/*.csv   calibration sweeps of configuration C (classifier training)
//   validation/<C>/*.csv    calibration sweeps to validate the classifier on
//   training/<C>/*.csv      load-model training sweeps
//   characterisation.csv    the actuator's blocked-force table (core/io/actuator_table.hpp)
//   manifest.json           optional, not read (statebench generate writes it)
// Configuration folders are taken in sorted (byte) order of their names; that order is the
// classifier's class order. Each folder name must be a configuration ("80-65-50") and every log
// in it a log of that configuration. Logs are read in sorted order of their file names.
// The data hash stored in the weights is the SHA-256 of the list of files read ("<path relative
// to DIR> <SHA-256 of the file>\n" per file, sorted), so edited or added logs change it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace sb::tools {

struct TrainArmClassifierArgs {
  std::string data;           // DIR
  std::string out;            // weights file to write
  std::string kind = "lstm";  // lstm | fc (estimators/softarm/config_classifier.hpp)
  int train_sweeps = 600;     // stitched training sweeps per configuration (Algorithm 1)
  int epochs = 500;           // upper bound (early stopping on the validation loss)
  int patience = 60;
  std::uint64_t seed = 1;  // stitching, weight initialisation, shuffling, dropout
  int threads = 2;
  bool force = false;  // replace an existing --out file
};

// Reads DIR/calibration and DIR/validation, stitches --train-sweeps sweeps per configuration
// from the recorded ones, trains est::ConfigClassifier, prints per-configuration precision and
// recall on the validation sweeps and writes the weights. Throws UsageError, before reading any
// log, when --out exists without --force, is a folder or lies under a file or a folder this user
// cannot write in, or when --kind is unknown; InputError naming the file (and line) for a missing
// folder, a folder name that is not a configuration, fewer than 2 configurations, validation
// configurations other than the calibration ones, an unreadable log or one of another
// configuration than its folder. Returns 0.
int train_arm_classifier_command(const TrainArmClassifierArgs& args);

struct TrainArmLoadArgs {
  std::string data;     // DIR
  std::string out_dir;  // folder receiving arm_load_<width>mm.pt
  int epochs = 200;
  int patience = 20;
  std::uint64_t seed = 1;  // weight initialisation, shuffling, dropout
  int threads = 2;
  bool force = false;  // replace existing output files
  // Networks that also read the pose around the segment (est::LoadModelInputs::kLoadStateAndPose),
  // written as arm_posed_load_<width>mm.pt.
  bool posed = false;
  // Which samples are tuples: LoadTupleOptions (tools/softarm/arm_models.hpp). Without a steady
  // window: every sample for the seed's networks, kPosedSteadyWindow_s with --posed (as the
  // scenarios' defaults).
  std::optional<double> steady_window_s;
  double steady_band_psi = 0.05;

  double effective_steady_window_s() const;
};

// Reads DIR/characterisation.csv (the quasistatic model) and DIR/training, makes the (u, kappa)
// tuples of every segment (tools/softarm/arm_models load_tuples), holds out every 5th tuple for
// validation, trains one est::LoadModel per segment width on u - P_qs(kappa, t) and writes
// OUT_DIR/arm_load_<width>mm.pt (the names softarm.load_model.weights_dir expects; with --posed
// the pose-reading networks, arm_posed_load_<width>mm.pt, on the tuples whose pose mocap saw
// whole). Prints per width the tuples, epochs and the validation RMS next to that of the
// quasistatic model alone.
// Trains every width before writing any file; the files are written as "<file>.partial" and
// renamed into place only when all were written, so a failure leaves OUT_DIR as it was (and makes
// no folder). Throws UsageError, before training, when an output file exists without --force or
// is a folder, or when OUT_DIR is a file, lies under one or cannot be written in; InputError
// naming the file for a missing or malformed table or log, a width with fewer than 2 tuples, or
// the errors of train_arm_classifier_command's folders. Returns 0.
int train_arm_load_command(const TrainArmLoadArgs& args);

}  // namespace sb::tools
