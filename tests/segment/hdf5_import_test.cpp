// The HDF5 episode import (ALOHA, robomimic) on tiny files written here with libhdf5's C API, and
// the grasp rule on hand-worked signals.
#include "seqsync/segment/hdf5_import.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "seqsync/data/error.hpp"

namespace seqsync {
namespace {

namespace fs = std::filesystem;

class Hdf5ImportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("seqsync-hdf5-test-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Creates `file` (or adds to it) a T x C dataset at `path` (intermediate groups created) of
  // `type` (H5T_NATIVE_FLOAT, H5T_NATIVE_DOUBLE, H5T_NATIVE_INT) from row-major doubles.
  static void write_dataset(const fs::path& file, const std::string& path, hsize_t T, hsize_t C,
                            const std::vector<double>& rows, hid_t type = H5T_NATIVE_DOUBLE) {
    ASSERT_EQ(rows.size(), T * C);
    const hid_t f = fs::exists(file) ? H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT)
                                     : H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    const hsize_t dims[2] = {T, C};
    const hid_t space = H5Screate_simple(2, dims, nullptr);
    const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    const hid_t ds = H5Dcreate2(f, path.c_str(), type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(ds, 0) << path;
    ASSERT_GE(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, rows.data()), 0);
    H5Dclose(ds);
    H5Pclose(lcpl);
    H5Sclose(space);
    H5Fclose(f);
  }

  // An ALOHA qpos of T samples: joint j of sample i is i + j / 100 (left) or -(i + j / 100)
  // (right); the grippers follow `left` and `right`.
  static std::vector<double> qpos(const std::vector<double>& left, const std::vector<double>& right) {
    std::vector<double> rows;
    for (size_t i = 0; i < left.size(); ++i) {
      for (int j = 0; j < 6; ++j) rows.push_back(static_cast<double>(i) + j / 100.0);
      rows.push_back(left[i]);
      for (int j = 0; j < 6; ++j) rows.push_back(-(static_cast<double>(i) + j / 100.0));
      rows.push_back(right[i]);
    }
    return rows;
  }

  std::string import_error(const std::vector<fs::path>& files, const Hdf5ImportConfig& config = {}) {
    try {
      import_hdf5(files, config);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  }

  fs::path dir_;
};

TEST(GraspSignal, HandWorkedHysteresis) {
  // Threshold 0.5, band 0.1: closes below 0.4 (sample 4), opens above 0.6 (sample 6); 0.45 and
  // 0.55 inside the band change nothing.
  Eigen::VectorXd opening(8);
  opening << 1.0, 0.6, 0.45, 0.55, 0.39, 0.5, 0.61, 0.7;
  Eigen::VectorXd expected(8);
  expected << 0, 0, 0, 0, 1, 1, 0, 0;
  EXPECT_EQ(grasp_signal(opening, 0.5, 0.1, GripperClosed::low), expected);
  // The first sample is closed when below the threshold, even inside the band.
  Eigen::VectorXd start(4), start_expected(4);
  start << 0.45, 0.3, 0.55, 0.65;
  start_expected << 1, 1, 1, 0;
  EXPECT_EQ(grasp_signal(start, 0.5, 0.1, GripperClosed::low), start_expected);
  // Closed high: mirrored.
  Eigen::VectorXd high(5), high_expected(5);
  high << 0.0, 0.4, 0.61, 0.5, 0.39;
  high_expected << 0, 0, 1, 1, 0;
  EXPECT_EQ(grasp_signal(high, 0.5, 0.1, GripperClosed::high), high_expected);
}

TEST_F(Hdf5ImportTest, AlohaEpisodesInJointSpace) {
  // Episode b (float32) closes its left gripper from 1 to 0; episode a (float64) only to 0.35,
  // with the set's extremes 0 and 1: threshold 0.5, band 0.1, so a closes at 0.35 < 0.4 (not at
  // 0.41) and opens at 0.62 > 0.6.
  const std::vector<double> close = {1.0, 1.0, 1.0, 0.9, 0.45, 0.0, 0.0, 0.0, 0.0, 0.0};
  const std::vector<double> partly = {1.0, 1.0, 1.0, 0.7, 0.41, 0.35, 0.35, 0.35, 0.62, 0.62};
  const std::vector<double> open(10, 1.0);
  write_dataset(dir_ / "b.hdf5", "/observations/qpos", 10, 14, qpos(close, open), H5T_NATIVE_FLOAT);
  write_dataset(dir_ / "a.hdf5", "/observations/qpos", 10, 14, qpos(partly, close));
  write_dataset(dir_ / "a.hdf5", "/action", 10, 14, qpos(partly, close));
  const DemoSet set = import_hdf5({dir_ / "b.hdf5", dir_ / "a.hdf5"}, Hdf5ImportConfig{});
  ASSERT_EQ(set.demos.size(), 2u);
  EXPECT_EQ(set.demos[0].name, "a.csv");
  EXPECT_EQ(set.demos[1].name, "b.csv");
  EXPECT_EQ(set.task.name, "aloha");
  EXPECT_EQ(set.task.rate_hz, 50.0);
  const std::vector<std::string> features = {
      "left.j0",  "left.j1",  "left.j2",  "left.j3",  "left.j4",  "left.j5",       "left.gripper", "right.j0",
      "right.j1", "right.j2", "right.j3", "right.j4", "right.j5", "right.gripper", "left.grasp",   "right.grasp"};
  EXPECT_EQ(set.task.features, features);
  ASSERT_EQ(set.task.flows.size(), 2u);
  EXPECT_EQ(set.task.flows[1].name, "right");
  EXPECT_EQ(set.task.flows[1].controls, (std::vector<int>{7, 8, 9, 10, 11, 12, 13}));  // joints and gripper
  EXPECT_EQ(set.task.flows[1].contacts, std::vector<int>{15});
  EXPECT_TRUE(set.task.flows[0].commands.empty());
  EXPECT_FALSE(set.labelled());
  const Demonstration& a = set.demos[0];
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(a.t[i], i / 50.0);
    EXPECT_EQ(a.F(3, i), i + 0.03);
    EXPECT_EQ(a.F(9, i), -(i + 0.02));
    EXPECT_EQ(a.F(6, i), partly[static_cast<size_t>(i)]);
  }
  const Eigen::RowVectorXd closes_at_5 = (Eigen::RowVectorXd(10) << 0, 0, 0, 0, 0, 1, 1, 1, 1, 1).finished();
  EXPECT_EQ(a.F.row(14), (Eigen::RowVectorXd(10) << 0, 0, 0, 0, 0, 1, 1, 1, 0, 0).finished());
  EXPECT_EQ(a.F.row(15), closes_at_5);
  // float32 values arrive as the float's exact value.
  EXPECT_EQ(set.demos[1].F(1, 2), static_cast<double>(static_cast<float>(2.01)));
  EXPECT_EQ(set.demos[1].F.row(14), closes_at_5);
  EXPECT_EQ(set.demos[1].F.row(15), Eigen::RowVectorXd::Zero(10));  // its right gripper stays open

  Hdf5ImportConfig here;
  here.isolate = false;
  EXPECT_EQ(content_hash(import_hdf5({dir_ / "b.hdf5", dir_ / "a.hdf5"}, here)), content_hash(set));

  // An explicit threshold and rate.
  Hdf5ImportConfig config;
  config.gripper_threshold = 0.8;
  config.rate_hz = 10.0;
  const DemoSet own = import_hdf5({dir_ / "a.hdf5"}, config);
  EXPECT_EQ(own.task.rate_hz, 10.0);
  EXPECT_EQ(own.demos[0].t[3], 0.3);
  // Band 0.1 x (1 - 0.35) of this set alone: closes below 0.735 (at 0.7), never opens (above 0.865).
  EXPECT_EQ(own.demos[0].F.row(14), (Eigen::RowVectorXd(10) << 0, 0, 0, 1, 1, 1, 1, 1, 1, 1).finished());
}

TEST_F(Hdf5ImportTest, AlohaErrorsNameFileAndDataset) {
  const std::vector<double> g(5, 1.0);
  const fs::path file = dir_ / "episode_3.hdf5";
  std::vector<double> twelve;
  for (int k = 0; k < 5 * 12; ++k) twelve.push_back(k);
  write_dataset(file, "/observations/qpos", 5, 12, twelve);
  EXPECT_EQ(import_error({file}), file.string() +
                                      ": /observations/qpos: expected shape T x 14 (left arm joints 0-5, left gripper "
                                      "6, right arm joints 7-12, right gripper 13), found 5 x 12");
  fs::remove(file);
  write_dataset(file, "/observations/qvel", 5, 14, qpos(g, g));
  EXPECT_EQ(import_error({file}), file.string() +
                                      ": /observations/qpos: missing: the aloha layout needs the joint positions, a T "
                                      "x 14 dataset (/observations has 'qvel')");
  fs::remove(file);
  write_dataset(file, "/observations/qpos", 5, 14, qpos(g, g), H5T_NATIVE_INT);
  EXPECT_EQ(import_error({file}), file.string() +
                                      ": /observations/qpos: expected 32- or 64-bit floating-point values, found "
                                      "32-bit integer values");
  fs::remove(file);
  write_dataset(file, "/observations/qpos", 5, 14, qpos(g, g));
  write_dataset(file, "/action", 4, 14, std::vector<double>(4 * 14, 0.0));
  EXPECT_EQ(import_error({file}),
            file.string() + ": /action: expected shape T = 5 x 14 as /observations/qpos, found 4 x 14");
  // A file on which libhdf5 1.10.8 crashes inside itself (found by fuzz_import_hdf5): bad input.
  const fs::path malformed = fs::path(SEQSYNC_SOURCE_DIR) / "tests/segment/hdf5/malformed_group_btree.hdf5";
  Hdf5ImportConfig robomimic;
  robomimic.layout = Hdf5Layout::robomimic;
  EXPECT_EQ(import_error({malformed}, robomimic).rfind(malformed.string() + ": ", 0), 0u);
  { std::ofstream(dir_ / "text.hdf5") << "not hdf5\n"; }
  EXPECT_EQ(import_error({dir_ / "text.hdf5"}),
            (dir_ / "text.hdf5").string() + ": not an HDF5 file (no HDF5 signature)");
  EXPECT_THROW(import_hdf5({}, Hdf5ImportConfig{}), ConfigError);
  Hdf5ImportConfig bad;
  bad.gripper_hysteresis = 0.5;
  EXPECT_EQ(check(bad), "--gripper-hysteresis: must be in [0, 0.5)");
  EXPECT_THROW(import_hdf5({file}, bad), ConfigError);
}

TEST_F(Hdf5ImportTest, RobomimicDemosAndRobots) {
  const fs::path file = dir_ / "transport.hdf5";
  for (const char* demo : {"demo_10", "demo_2"}) {
    for (int r = 0; r < 2; ++r) {
      std::vector<double> joints, gripper;
      for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 7; ++j) joints.push_back(r * 100 + i + j / 10.0);
        const double w = i < 2 ? 0.04 : 0.01;  // a Panda's fingers at +-w
        gripper.push_back(w);
        gripper.push_back(-w);
      }
      const std::string obs = std::string("/data/") + demo + "/obs/robot" + std::to_string(r);
      write_dataset(file, obs + "_joint_pos", 4, 7, joints);
      write_dataset(file, obs + "_gripper_qpos", 4, 2, gripper);
    }
  }
  Hdf5ImportConfig config;
  config.layout = Hdf5Layout::robomimic;
  const DemoSet set = import_hdf5({file}, config);
  ASSERT_EQ(set.demos.size(), 2u);
  EXPECT_EQ(set.demos[0].name, "transport_demo_10.csv");
  EXPECT_EQ(set.demos[1].name, "transport_demo_2.csv");
  EXPECT_EQ(set.task.rate_hz, 20.0);
  ASSERT_EQ(set.task.features.size(), 2u * 9 + 2);
  EXPECT_EQ(set.task.features[9], "robot1.j0");
  EXPECT_EQ(set.task.features[8], "robot0.gripper1");
  EXPECT_EQ(set.task.flows[1].controls, (std::vector<int>{9, 10, 11, 12, 13, 14, 15, 16, 17}));
  EXPECT_EQ(set.task.flows[1].contacts, std::vector<int>{19});
  EXPECT_EQ(set.demos[0].F(9 + 3, 2), 100 + 2 + 0.3);
  EXPECT_EQ(set.demos[0].F(8, 0), -0.04);
  EXPECT_EQ(set.demos[0].F.row(19), (Eigen::RowVectorXd(4) << 0, 0, 1, 1).finished());

  // Read in this process, the same set as through the child process.
  Hdf5ImportConfig here = config;
  here.isolate = false;
  EXPECT_EQ(content_hash(import_hdf5({file}, here)), content_hash(set));

  // A later demonstration with other joints is refused, naming both.
  std::vector<double> six(4 * 6, 0.0), two(4 * 2, 0.0);
  write_dataset(file, "/data/demo_3/obs/robot0_joint_pos", 4, 6, six);
  write_dataset(file, "/data/demo_3/obs/robot0_gripper_qpos", 4, 2, two);
  write_dataset(file, "/data/demo_3/obs/robot1_joint_pos", 4, 7, std::vector<double>(28, 0.0));
  write_dataset(file, "/data/demo_3/obs/robot1_gripper_qpos", 4, 2, two);
  EXPECT_EQ(import_error({file}, config), file.string() +
                                              ": /data/demo_3/obs/robot0_joint_pos: expected shape T x 7 (as " +
                                              file.string() + ":/data/demo_2/obs/robot0_joint_pos), found 4 x 6");
}

}  // namespace
}  // namespace seqsync
