// seqsync import hdf5 FILE.hdf5... -o DIR [--layout aloha|robomimic] [--rate HZ] [--gripper-threshold X]
//   [--gripper-closed low|high] [--gripper-hysteresis F] [--force]: the options (import_hdf5.hpp).
#include "import_hdf5.hpp"

namespace seqsync::cli {

Runner add_import_hdf5(CLI::App& group, std::function<void(const Hdf5Command&)> run) {
  CLI::App* hdf5 = group.add_subcommand(
      "hdf5",
      "HDF5 episodes (ALOHA episode_N.hdf5, robomimic data/demo_N) in joint space: one flow per arm, its joints and "
      "gripper as controls, its grasp as a 0/1 contact");
  auto h = std::make_shared<Hdf5Command>();
  hdf5->add_option("FILE", h->files, "HDF5 files (aloha: one episode each; robomimic: data/demo_N groups)")->required();
  hdf5->add_option("-o,--output", h->dir, "Folder to write (task.json + CSVs)")->required();
  hdf5->add_option("--layout", h->layout,
                   "aloha: /observations/qpos T x 14 (left joints 0-5, gripper 6, right joints 7-12, gripper 13), "
                   "one <stem>.csv per file; robomimic: data/demo_N/obs/robotR_joint_pos and robotR_gripper_qpos, "
                   "one <stem>_demo_N.csv per demonstration")
      ->check(CLI::IsMember({"aloha", "robomimic"}))
      ->capture_default_str();
  hdf5->add_option("--rate", h->config.rate_hz, "Sample rate in Hz, t = i / rate (default: aloha 50, robomimic 20)")
      ->check(positive_number());
  CLI::Option* threshold =
      hdf5->add_option(
              "--gripper-threshold", h->gripper_threshold,
              "Gripper signal at which the grasp closes (aloha: qpos 6 and 13; robomimic: mean |gripper_qpos|); "
              "default: midway between the set's extremes of each gripper")
          ->type_name("X");
  hdf5->add_option("--gripper-closed", h->gripper_closed,
                   "Which end of the gripper signal is closed: low (ALOHA, parallel fingers) or high (Robotiq angles)")
      ->check(CLI::IsMember({"low", "high"}))
      ->capture_default_str();
  hdf5->add_option("--gripper-hysteresis", h->config.gripper_hysteresis,
                   "Half-width of the band around the threshold the signal must cross, as a fraction of the set's "
                   "gripper range")
      ->check(in_range(0, 0.49))
      ->capture_default_str();
  hdf5->add_flag("--force", h->force, "Replace an existing non-empty output folder");
  return [h, hdf5, threshold, run]() {
    if (!hdf5->parsed()) return;
    h->gripper_threshold_given = threshold->count() > 0;
    run(*h);
  };
}

}  // namespace seqsync::cli
