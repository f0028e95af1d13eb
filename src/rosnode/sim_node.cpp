// seqsync ros sim: a scene's Simulation as a ROS node publishing what a real robot's drivers would
// (docs/ros.md): /clock, the hands on /tf, the objects' poses, the contacts, the joint states; it
// drives each flow's attractor to the latest /seqsync/<flow>/goal and judges the outcome with the
// scene's rules.
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <mujoco/mujoco.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Empty.h>
#include <std_msgs/Float64.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "ros_common.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/interrupt.hpp"
#include "seqsync/data/random.hpp"
#include "seqsync/ros/scene_topic_map.hpp"
#include "seqsync/rosnode/live_executor.hpp"
#include "seqsync/rosnode/nodes.hpp"
#include "seqsync/sim/simulation.hpp"

namespace seqsync::rosnode {

namespace {

constexpr std::uint64_t kJitterStream = 0x726f7373696dULL;  // "rossim"

// The latest command of one flow from the executor.
struct Command {
  std::string mp;  // /seqsync/<flow>/mp
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();
  bool has_goal = false;
  bool grip = false;
  // What was applied to the simulation last.
  std::string applied_mp;
  Eigen::Vector3d applied_goal = Eigen::Vector3d::Constant(std::nan(""));
  bool applied_grip = false;
};

void set_pose(geometry_msgs::Pose& p, const double* pos, const double* quat) {
  p.position.x = pos[0];
  p.position.y = pos[1];
  p.position.z = pos[2];
  p.orientation.w = quat[0];
  p.orientation.x = quat[1];
  p.orientation.y = quat[2];
  p.orientation.z = quat[3];
}

}  // namespace

bool run_sim_node(const SimNodeOptions& opt) {
  if (!(opt.rate > 0.0 && opt.rate <= 100.0)) throw ConfigError("--rate must be a factor of real time in (0, 100]");
  if (!(opt.max_speed >= 0.0) || !(opt.omega >= 0.0) || !std::isfinite(opt.max_speed) || !std::isfinite(opt.omega))
    throw ConfigError("--max-speed and --omega must be non-negative (0: the simulation's defaults)");
  const std::shared_ptr<const sim::SceneModel> scene = sim::SceneModel::load(opt.scene);
  const sim::SceneSpec& spec = scene->spec();
  sim::SimConfig config;
  SeededRandom rng(derive_seed(opt.seed, kJitterStream));
  for (const sim::ObjectSpec& o : spec.objects) {
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    if (opt.start_jitter)
      for (int k = 0; k < 3; ++k) offset[k] = o.jitter[k] > 0.0 ? rng.uniform(-o.jitter[k], o.jitter[k]) : 0.0;
    config.object_offsets.push_back(offset);
  }
  sim::Simulation sim(scene, config);
  const int flows = sim.num_flows();
  // The learned attractor speeds, by MP name (the goal message does not carry them).
  std::vector<std::vector<std::pair<std::string, double>>> speeds(static_cast<size_t>(flows));
  if (!opt.model.empty()) speeds = model_mp_speeds(opt.model, sim.task().features);

  init_ros(opt.node_name, opt.ros_arguments);
  // Nodes started after this one see sim time; start the sim before the executor (docs/ros.md).
  ros::param::set("/use_sim_time", true);
  ros::NodeHandle nh;
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  const TopicMap map = scene_topic_map(spec, sim.task().rate_hz);

  ros::Publisher clock = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  ros::Publisher tf = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
  ros::Publisher outcome = nh.advertise<std_msgs::String>("/seqsync_sim/outcome", 1, true);
  ros::Publisher start = nh.advertise<std_msgs::Empty>("/seqsync/start", 1, true);
  std::vector<ros::Publisher> poses, contacts, joints;
  for (const sim::ObjectSpec& o : spec.objects)
    poses.push_back(nh.advertise<geometry_msgs::PoseStamped>(object_pose_topic(o.name), 10));
  for (const sim::ContactSpec& c : spec.contacts)
    contacts.push_back(nh.advertise<std_msgs::Bool>(feature_topic(c.feature), 10));
  for (const sim::ArmSpec& a : spec.arms)
    joints.push_back(nh.advertise<sensor_msgs::JointState>(joint_states_topic(a.flow), 10));

  std::vector<Command> commands(static_cast<size_t>(flows));
  std::vector<ros::Subscriber> subs;
  for (int c = 0; c < flows; ++c) {
    Command& cmd = commands[static_cast<size_t>(c)];
    const std::string& flow = spec.arms[static_cast<size_t>(c)].flow;
    subs.push_back(nh.subscribe<geometry_msgs::PointStamped>(
        "/seqsync/" + flow + "/goal", 10,
        [&cmd](const geometry_msgs::PointStamped::ConstPtr& m) {
          cmd.goal = Eigen::Vector3d(m->point.x, m->point.y, m->point.z);
          cmd.has_goal = true;
        },
        {}, hints));
    subs.push_back(nh.subscribe<std_msgs::String>(
        "/seqsync/" + flow + "/mp", 10, [&cmd](const std_msgs::String::ConstPtr& m) { cmd.mp = m->data; }, {}, hints));
    if (spec.arms[static_cast<size_t>(c)].has_gripper())
      subs.push_back(nh.subscribe<std_msgs::Float64>(
          grip_topic(flow), 10, [&cmd](const std_msgs::Float64::ConstPtr& m) { cmd.grip = m->data >= 0.5; }, {},
          hints));
  }

  // The messages, preallocated.
  tf2_msgs::TFMessage tf_msg;
  tf_msg.transforms.resize(static_cast<size_t>(flows));
  for (int c = 0; c < flows; ++c) {
    tf_msg.transforms[static_cast<size_t>(c)].header.frame_id = map.world_frame;
    tf_msg.transforms[static_cast<size_t>(c)].child_frame_id = hand_frame(spec.arms[static_cast<size_t>(c)].flow);
  }
  std::vector<geometry_msgs::PoseStamped> pose_msgs(spec.objects.size());
  for (auto& p : pose_msgs) p.header.frame_id = map.world_frame;
  std::vector<sensor_msgs::JointState> joint_msgs(spec.arms.size());
  for (size_t c = 0; c < spec.arms.size(); ++c) {
    joint_msgs[c].name = spec.arms[c].joints;
    joint_msgs[c].position.resize(spec.arms[c].joints.size());
    joint_msgs[c].velocity.resize(spec.arms[c].joints.size());
  }
  std_msgs::Bool contact_msg;
  rosgraph_msgs::Clock clock_msg;
  std::vector<double> x(sim.task().features.size());
  const mjData* d = sim.mujoco_data();

  const auto publish_state = [&]() {
    const ros::Time stamp(sim.time());
    for (int c = 0; c < flows; ++c) {
      const int site = scene->arms()[static_cast<size_t>(c)].site;
      double quat[4];
      mju_mat2Quat(quat, d->site_xmat + 9 * site);
      auto& t = tf_msg.transforms[static_cast<size_t>(c)];
      t.header.stamp = stamp;
      const double* p = d->site_xpos + 3 * site;
      t.transform.translation.x = p[0];
      t.transform.translation.y = p[1];
      t.transform.translation.z = p[2];
      t.transform.rotation.w = quat[0];
      t.transform.rotation.x = quat[1];
      t.transform.rotation.y = quat[2];
      t.transform.rotation.z = quat[3];
      const auto& arm = scene->arms()[static_cast<size_t>(c)];
      auto& js = joint_msgs[static_cast<size_t>(c)];
      js.header.stamp = stamp;
      for (size_t j = 0; j < arm.qpos.size(); ++j) {
        js.position[j] = d->qpos[arm.qpos[j]];
        js.velocity[j] = d->qvel[arm.dofs[j]];
      }
      joints[static_cast<size_t>(c)].publish(js);
    }
    tf.publish(tf_msg);
    for (size_t o = 0; o < spec.objects.size(); ++o) {
      const int body = scene->objects()[o].body;
      pose_msgs[o].header.stamp = stamp;
      set_pose(pose_msgs[o].pose, d->xpos + 3 * body, d->xquat + 4 * body);
      poses[o].publish(pose_msgs[o]);
    }
    for (size_t k = 0; k < spec.contacts.size(); ++k) {
      contact_msg.data = sim.touching(spec.contacts[k].a, spec.contacts[k].b);
      contacts[k].publish(contact_msg);
    }
    // The clock last: an executor stepping on a timer of ROS time sees this tick's state.
    clock_msg.clock = stamp;
    clock.publish(clock_msg);
  };

  // Wait for the executor: every flow's goal has a publisher, and the state has a subscriber.
  const auto wait_until = std::chrono::steady_clock::now() + std::chrono::duration<double>(opt.wait);
  for (;;) {
    bool ready = tf.getNumSubscribers() > 0;
    for (const ros::Publisher& p : poses) ready = ready || p.getNumSubscribers() > 0;
    for (const ros::Publisher& p : contacts) ready = ready || p.getNumSubscribers() > 0;
    for (size_t k = 0; k < subs.size(); ++k) ready = ready && subs[k].getNumPublishers() > 0;
    if (ready) break;
    if (!ros::ok() || interrupt_requested()) return false;
    if (std::chrono::steady_clock::now() > wait_until) {
      ros::shutdown();
      throw MachineError("ros sim: no executor publishing /seqsync/<flow>/goal and /mp for every flow after " +
                         std::to_string(opt.wait) + " s (start `seqsync ros executor`)");
    }
    ros::WallDuration(0.02).sleep();
  }
  // Publishes the state at time 0 (and /clock 0), then signals the start.
  publish_state();
  ros::WallDuration(0.05).sleep();
  start.publish(std_msgs::Empty());

  const double period = sim.control_period();
  const auto wall0 = std::chrono::steady_clock::now();
  const double timeout = sim.timeout();
  long ticks = 0;
  while (!sim.outcome().decided() && sim.time() < timeout + 1e-9 && ros::ok() && !interrupt_requested()) {
    // The executor's latest commands, applied once each (a new MP, a moved goal, a new grip).
    ros::getGlobalCallbackQueue()->callAvailable();
    for (int c = 0; c < flows; ++c) {
      Command& cmd = commands[static_cast<size_t>(c)];
      if (!cmd.has_goal) continue;
      if (cmd.mp == cmd.applied_mp && cmd.goal == cmd.applied_goal && cmd.grip == cmd.applied_grip) continue;
      sim::MovementPrimitive mp;
      mp.name = cmd.mp;
      mp.goal = cmd.goal;
      mp.grip = cmd.grip;
      mp.omega = opt.omega;
      mp.max_speed = opt.max_speed;
      for (const auto& [name, speed] : speeds[static_cast<size_t>(c)])
        if (name == cmd.mp && speed > 0.0 && opt.max_speed == 0.0) mp.max_speed = speed;
      if (sim.set_primitive(c, mp) != sim::SimStatus::ok) continue;  // a non-finite goal: the flow keeps its MP
      cmd.applied_mp = cmd.mp;
      cmd.applied_goal = cmd.goal;
      cmd.applied_grip = cmd.grip;
    }
    if (sim.control_tick() != sim::SimStatus::ok) break;
    ++ticks;
    publish_state();
    // Paced at rate x real time.
    std::this_thread::sleep_until(wall0 +
                                  std::chrono::duration<double>(static_cast<double>(ticks) * period / opt.rate));
  }
  if (interrupt_requested() || !ros::ok()) {
    ros::shutdown();
    return false;
  }
  sim::Outcome result = sim.outcome();
  if (!result.decided()) {
    result.status = sim::OutcomeStatus::failure;
    result.reason = sim.error().empty() ? sim::kTimeout : sim::kSimError;
    result.time = sim.time();
    result.detail = sim.error().empty() ? "not finished within the time limit" : sim.error();
  }
  std_msgs::String text;
  text.data = result.success() ? "success" : "failure: " + result.reason;
  outcome.publish(text);
  nlohmann::json j = {{"outcome", sim::to_string(result.status)},
                      {"reason", result.success() ? nlohmann::json() : nlohmann::json(result.reason)},
                      {"time", result.time},
                      {"detail", result.detail},
                      {"ticks", ticks}};
  if (opt.json)
    std::cout << j.dump(2) << "\n" << std::flush;
  else
    std::cout << "outcome " << (result.success() ? "success" : "failure (" + result.reason + ")") << " after "
              << result.time << " s" << (result.detail.empty() ? "" : ": " + result.detail) << "\n"
              << std::flush;
  // Let the latched outcome reach its subscribers before leaving.
  const auto linger = std::chrono::steady_clock::now() + std::chrono::milliseconds(300);
  while (std::chrono::steady_clock::now() < linger && ros::ok())
    ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.02));
  ros::shutdown();
  return result.success();
}

}  // namespace seqsync::rosnode
