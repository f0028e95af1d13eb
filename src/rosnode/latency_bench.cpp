#include "seqsync/rosnode/latency_bench.hpp"

#include <fcntl.h>
#include <geometry_msgs/PointStamped.h>
#include <netinet/in.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <signal.h>
#include <spawn.h>
#include <std_msgs/Empty.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <thread>

#include "ros_common.hpp"
#include "seqsync/data/error.hpp"

extern char** environ;

namespace seqsync::rosnode {

namespace {

using Clock = std::chrono::steady_clock;

int free_port() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t n = sizeof a;
  if (s < 0 || ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &n) != 0)
    throw MachineError(std::string("no free loopback port: ") + std::strerror(errno));
  ::close(s);
  return ntohs(a.sin_port);
}

pid_t spawn(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t quiet;
  posix_spawn_file_actions_init(&quiet);
  posix_spawn_file_actions_addopen(&quiet, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&quiet, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int r = ::posix_spawnp(&pid, args[0].c_str(), &quiet, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&quiet);
  if (r != 0) throw MachineError("cannot run " + args[0] + ": " + std::strerror(r));
  return pid;
}

// SIGINT, then SIGKILL after 5 s; reaps it.
void stop(pid_t pid) {
  if (pid <= 0) return;
  ::kill(pid, SIGINT);
  int status = 0;
  for (int i = 0; i < 100; ++i) {
    if (::waitpid(pid, &status, WNOHANG) == pid) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
}

struct Processes {
  pid_t master = -1, executor = -1;
  std::filesystem::path home;
  ~Processes() {
    stop(executor);
    stop(master);
    std::error_code ec;
    if (!home.empty()) std::filesystem::remove_all(home, ec);
  }
};

}  // namespace

nlohmann::json ros_latency_bench(const LatencyBenchConfig& config, long (*count_allocations)(bool start)) {
  Processes procs;
  char home[] = "/tmp/seqsync-bench-ros.XXXXXX";
  if (::mkdtemp(home) == nullptr)
    throw MachineError(std::string("cannot create a temporary folder: ") + std::strerror(errno));
  procs.home = home;
  const int port = free_port();
  const std::string uri = "http://127.0.0.1:" + std::to_string(port);
  ::setenv("ROS_MASTER_URI", uri.c_str(), 1);
  ::setenv("ROS_IP", "127.0.0.1", 1);
  ::setenv("ROS_HOSTNAME", "127.0.0.1", 1);
  ::setenv("ROS_HOME", home, 1);
  ::setenv("ROS_LOG_DIR", home, 1);
  procs.master = spawn({"rosmaster", "--core", "-p", std::to_string(port)});
  init_ros("seqsync_bench");  // waits for the master
  procs.executor =
      spawn({config.seqsync, "ros", "executor", config.model, "--map", config.map, "--tick-on", config.topic});

  ros::NodeHandle nh;
  ros::Publisher state = nh.advertise<sensor_msgs::JointState>(config.topic, 10);
  ros::Publisher start = nh.advertise<std_msgs::Empty>("/seqsync/start", 10);
  long received = 0;
  Clock::time_point arrived;
  ros::Subscriber goal = nh.subscribe<geometry_msgs::PointStamped>(
      config.goal_topic, 100,
      [&](const geometry_msgs::PointStamped::ConstPtr&) {
        arrived = Clock::now();
        ++received;
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  ros::CallbackQueue* queue = ros::getGlobalCallbackQueue();
  const auto until = Clock::now() + std::chrono::seconds(30);
  while (state.getNumSubscribers() == 0 || start.getNumSubscribers() == 0 || goal.getNumPublishers() == 0) {
    if (Clock::now() > until) throw MachineError("ros bench: the executor did not connect within 30 s");
    queue->callAvailable(ros::WallDuration(0.01));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  queue->callAvailable();

  sensor_msgs::JointState msg;
  msg.name = config.joints;
  msg.position.resize(config.joints.size());
  std::vector<double> latency_us;
  latency_us.reserve(static_cast<size_t>(config.ticks));
  long lost = 0, allocations = 0;
  const bool counted = count_allocations(false) >= 0;
  const size_t n = config.samples.size();
  for (int k = 0; k < config.ticks; ++k) {
    const size_t i = static_cast<size_t>(k) % n;
    if (std::find(config.demo_starts.begin(), config.demo_starts.end(), static_cast<int>(i)) !=
        config.demo_starts.end()) {
      start.publish(std_msgs::Empty());  // a new run from this demonstration's start
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    std::copy(config.samples[i].begin(), config.samples[i].end(), msg.position.begin());
    msg.header.stamp = ros::Time::now();
    const long before = received;
    const long a0 = count_allocations(true);
    const Clock::time_point sent = Clock::now();
    state.publish(msg);
    const long a1 = count_allocations(false);
    allocations += a1 - a0;
    const auto deadline = sent + std::chrono::milliseconds(200);
    while (received == before && Clock::now() < deadline) queue->callAvailable(ros::WallDuration(0.0005));
    if (received == before) {
      ++lost;
      continue;
    }
    latency_us.push_back(std::chrono::duration<double, std::micro>(arrived - sent).count());
  }
  ros::shutdown();
  if (latency_us.empty()) throw MachineError("ros bench: no goal message came back");
  std::vector<double> sorted = latency_us;
  std::sort(sorted.begin(), sorted.end());
  const auto at = [&](double q) {
    return sorted[std::min(sorted.size() - 1, static_cast<size_t>(q * static_cast<double>(sorted.size())))];
  };
  double sum = 0.0;
  for (double v : sorted) sum += v;
  return {{"ticks", config.ticks},
          {"latency_us",
           {{"p50", at(0.5)},
            {"p99", at(0.99)},
            {"mean", sum / static_cast<double>(sorted.size())},
            {"max", sorted.back()}}},
          {"lost", lost},
          {"publish_allocations_per_message",
           counted ? nlohmann::json(static_cast<double>(allocations) / config.ticks) : nlohmann::json(nullptr)},
          {"target_p99_us", 1000}};
}

}  // namespace seqsync::rosnode
