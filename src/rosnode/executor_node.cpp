// seqsync ros executor: the LiveExecutor fed by the topic map's sources, publishing each flow's MP,
// goal, grip and the status (docs/ros.md).
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Empty.h>
#include <std_msgs/Float64.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "ros_common.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/interrupt.hpp"
#include "seqsync/data/option_text.hpp"
#include "seqsync/data/text_fields.hpp"
#include "seqsync/ros/topic_map.hpp"
#include "seqsync/rosnode/live_executor.hpp"
#include "seqsync/rosnode/nodes.hpp"

namespace seqsync::rosnode {

namespace {

// Everything the node holds; one thread (the spin loop) runs every callback.
class ExecutorNode {
 public:
  ExecutorNode(LiveExecutor& live, const TopicMap& map, const ExecutorNodeOptions& opt)
      : map_(map),
        live_(live),
        opt_(opt),
        tf_(map),
        fed_(fed_mask(map)),
        mp_sent_(static_cast<size_t>(live.num_flows()), false) {}

  void connect(ros::NodeHandle& nh) {
    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
    for (size_t s = 0; s < map_.sources.size(); ++s) subscribe(nh, s, hints);
    if (tf_.needed()) {
      subs_.push_back(nh.subscribe<tf2_msgs::TFMessage>(
          "/tf", 100, [this](const tf2_msgs::TFMessage::ConstPtr& m) { on_tf(*m, false); }, {}, hints));
      subs_.push_back(nh.subscribe<tf2_msgs::TFMessage>(
          "/tf_static", 100, [this](const tf2_msgs::TFMessage::ConstPtr& m) { on_tf(*m, true); }, {}, hints));
    }
    subs_.push_back(nh.subscribe<std_msgs::Empty>("/seqsync/start", 10, [this](const std_msgs::Empty::ConstPtr&) {
      live_.start(ros::Time::now().toSec());
      t0_ = -1.0;
    }));
    const int flows = live_.num_flows();
    status_msg_.status.resize(static_cast<size_t>(flows));
    for (int c = 0; c < flows; ++c) {
      const std::string& name = live_.flow_name(c);
      Outputs o;
      o.mp = nh.advertise<std_msgs::String>("/seqsync/" + name + "/mp", 1, /*latch=*/true);
      o.goal = nh.advertise<geometry_msgs::PointStamped>("/seqsync/" + name + "/goal", 10);
      if (live_.has_grip(c)) o.grip = nh.advertise<std_msgs::Float64>("/seqsync/" + name + "/grip", 10);
      o.goal_msg.header.frame_id = map_.world_frame;
      o.mp_msg.data.reserve(64);
      outputs_.push_back(std::move(o));
      // The status entries, preallocated: a tick only assigns short texts into reserved strings.
      diagnostic_msgs::DiagnosticStatus& s = status_msg_.status[static_cast<size_t>(c)];
      s.name = "seqsync/" + name;
      s.hardware_id = name;
      s.message.reserve(64);
      s.values.resize(3);
      s.values[0].key = "mp";
      s.values[1].key = "stale_input";
      s.values[2].key = "input_age";
      for (auto& kv : s.values) kv.value.reserve(64);
    }
    status_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/seqsync/status", 10);
    if (opt_.tick_on.empty()) {
      const double rate = opt_.rate > 0.0 ? opt_.rate : live_.rate_hz();
      // Under use_sim_time (ros sim's /clock) a timer of ROS time: one step per simulated control
      // period, however fast the simulation is paced. Otherwise a steady (monotonic) timer.
      if (ros::Time::isSimTime())
        sim_timer_ = nh.createTimer(ros::Duration(1.0 / rate), [this](const ros::TimerEvent&) { tick(); });
      else
        timer_ = nh.createSteadyTimer(ros::WallDuration(1.0 / rate), [this](const ros::SteadyTimerEvent&) { tick(); });
    }
  }

  bool finished() const { return opt_.duration > 0.0 && t0_ >= 0.0 && ros::Time::now().toSec() - t0_ > opt_.duration; }

  // One control tick at the current ROS time (sim time under use_sim_time).
  void tick() {
    const double t = ros::Time::now().toSec();
    if (!live_.started()) {
      if (opt_.wait_start || t <= 0.0) return publish_status(t, TickResult::not_started);
      live_.start(t);
    }
    if (live_.started() && t0_ < 0.0) t0_ = t;
    const TickResult r = live_.tick(t);
    if (r == TickResult::same_time || r == TickResult::not_started) return;
    publish_outputs(t);
    publish_status(t, r);
  }

 private:
  struct Outputs {
    ros::Publisher mp, goal, grip;
    std_msgs::String mp_msg;
    geometry_msgs::PointStamped goal_msg;
    std_msgs::Float64 grip_msg;
  };

 public:
  static std::vector<bool> fed_mask(const TopicMap& map) {
    std::vector<bool> fed(map.task.features.size(), false);
    for (const TopicSource& s : map.sources)
      for (int f : s.features) fed[static_cast<size_t>(f)] = true;
    // Commands (a flow's grip) are the executor's own, even when the map names a topic for them.
    for (size_t c = 0; c < map.task.flows.size(); ++c) {
      const int g = map.task.feature_index(map.task.flows[c].name + ".grip");
      if (g >= 0) fed[static_cast<size_t>(g)] = false;
    }
    return fed;
  }

 private:
  void set(const TopicSource& src, size_t k, double v, double now) { live_.set_feature(src.features[k], v, now); }

  void after_source(const TopicSource& src) {
    if (!opt_.tick_on.empty() && src.topic == opt_.tick_on) tick();
  }

  void subscribe(ros::NodeHandle& nh, size_t index, const ros::TransportHints& hints) {
    const TopicSource& src = map_.sources[index];
    // A command's source (a flow's grip: the executor's own output) is not an input.
    bool fed = false;
    for (int f : src.features) fed = fed || fed_[static_cast<size_t>(f)];
    if (!fed) return;
    switch (src.kind) {
      case SourceKind::tf:
        return;  // from /tf and /tf_static (on_tf)
      case SourceKind::pose:
        return listen<geometry_msgs::PoseStamped>(nh, src, hints, [this, &src](const auto& m, double t) {
          const auto& p = m.pose.position;
          const auto& q = m.pose.orientation;
          const double v[7] = {p.x, p.y, p.z, q.w, q.x, q.y, q.z};
          for (size_t k = 0; k < src.features.size(); ++k) set(src, k, v[k], t);
        });
      case SourceKind::point:
        return listen<geometry_msgs::PointStamped>(nh, src, hints, [this, &src](const auto& m, double t) {
          const double v[3] = {m.point.x, m.point.y, m.point.z};
          for (size_t k = 0; k < src.features.size(); ++k) set(src, k, v[k], t);
        });
      case SourceKind::joint_state:
        // Joints by name (a driver may order them as it likes, or publish a subset): a joint
        // missing from this message keeps its value and age. Each joint's place in the previous
        // message is tried first, so a driver's fixed order costs one comparison per joint.
        return listen<sensor_msgs::JointState>(
            nh, src, hints,
            [this, &src, at = std::vector<size_t>(src.joints.size(), 0)](const auto& m, double t) mutable {
              const size_t n = std::min(m.name.size(), m.position.size());
              for (size_t k = 0; k < src.joints.size(); ++k) {
                size_t j = at[k];
                if (j >= n || m.name[j] != src.joints[k]) {
                  for (j = 0; j < n && m.name[j] != src.joints[k];) ++j;
                  if (j == n) continue;
                  at[k] = j;
                }
                set(src, k, m.position[j], t);
              }
            });
      case SourceKind::boolean:
        return listen<std_msgs::Bool>(nh, src, hints,
                                      [this, &src](const auto& m, double t) { set(src, 0, m.data ? 1.0 : 0.0, t); });
      case SourceKind::float64:
        return listen<std_msgs::Float64>(nh, src, hints,
                                         [this, &src](const auto& m, double t) { set(src, 0, m.data, t); });
    }
  }

  // Subscribes to a source's topic: read(message, t) sets the source's features from one message
  // received at ROS time t, then the tick rule runs.
  template <class Message, class Read>
  void listen(ros::NodeHandle& nh, const TopicSource& src, const ros::TransportHints& hints, Read read) {
    subs_.push_back(nh.subscribe<Message>(
        src.topic, 10,
        [this, &src, read](const typename Message::ConstPtr& m) mutable {
          read(*m, ros::Time::now().toSec());
          after_source(src);
        },
        {}, hints));
  }

  void on_tf(const tf2_msgs::TFMessage& m, bool is_static) {
    const double t = ros::Time::now().toSec();
    for (const auto& e : m.transforms) {
      const auto& tr = e.transform.translation;
      const auto& q = e.transform.rotation;
      tf_.update(e.header.frame_id, e.child_frame_id, {tr.x, tr.y, tr.z, q.w, q.x, q.y, q.z}, is_static ? -1.0 : t);
    }
    // Every tf source whose chain is complete gets its value, aged by its oldest moving edge.
    for (int k = 0; k < tf_.num_sources(); ++k) {
      double v[7], arrival = 0.0;
      if (!tf_.lookup(k, v, arrival)) continue;
      const TopicSource& src = tf_.source(k);
      for (size_t i = 0; i < src.features.size(); ++i)
        live_.set_feature(src.features[i], v[i], arrival < 0.0 ? t : arrival);
    }
  }

  void publish_outputs(double t) {
    const ros::Time stamp(t);
    for (int c = 0; c < live_.num_flows(); ++c) {
      if (live_.node(c) < 0) continue;
      Outputs& o = outputs_[static_cast<size_t>(c)];
      if (live_.switched(c) || !mp_sent_[static_cast<size_t>(c)]) {
        o.mp_msg.data = live_.mp_name(c);  // into the reserved capacity
        o.mp.publish(o.mp_msg);
        mp_sent_[static_cast<size_t>(c)] = true;
      }
      o.goal_msg.header.stamp = stamp;
      ++o.goal_msg.header.seq;
      o.goal_msg.point.x = live_.goal(c).x();
      o.goal_msg.point.y = live_.goal(c).y();
      o.goal_msg.point.z = live_.goal(c).z();
      o.goal.publish(o.goal_msg);
      if (live_.has_grip(c)) {
        o.grip_msg.data = live_.grip(c);
        o.grip.publish(o.grip_msg);
      }
    }
  }

  void publish_status(double t, TickResult r) {
    status_msg_.header.stamp = ros::Time(std::max(t, 0.0));
    for (int c = 0; c < live_.num_flows(); ++c) {
      diagnostic_msgs::DiagnosticStatus& s = status_msg_.status[static_cast<size_t>(c)];
      const LiveStatus st = r == TickResult::not_started ? LiveStatus::not_started : live_.status(c);
      const bool warn = st == LiveStatus::stale || st == LiveStatus::rejected || st == LiveStatus::stalled;
      s.level = warn ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK;
      s.message = to_string(st);
      s.values[0].value = live_.mp_name(c);
      const int f = st == LiveStatus::stale ? live_.stale_feature() : -1;
      if (f >= 0)
        s.values[1].value = live_.feature_name(f);
      else
        s.values[1].value.clear();
      write_seconds(s.values[2].value, f >= 0 ? live_.stale_age() : 0.0);
    }
    status_.publish(status_msg_);
  }

  // "0.123" into a reserved string without allocating (std::to_chars).
  static void write_seconds(std::string& out, double s) {
    char buf[32];
    const int n = std::isfinite(s) ? std::snprintf(buf, sizeof buf, "%.3f", s) : std::snprintf(buf, sizeof buf, "inf");
    out.assign(buf, static_cast<size_t>(n));
  }

  const TopicMap& map_;
  LiveExecutor& live_;
  ExecutorNodeOptions opt_;
  LiveTf tf_;
  std::vector<bool> fed_;
  std::vector<ros::Subscriber> subs_;
  std::vector<Outputs> outputs_;
  std::vector<bool> mp_sent_;
  ros::Publisher status_;
  diagnostic_msgs::DiagnosticArray status_msg_;
  ros::SteadyTimer timer_;
  ros::Timer sim_timer_;
  double t0_ = -1.0;
};

}  // namespace

void run_executor_node(const ExecutorNodeOptions& given) {
  ExecutorNodeOptions opt = given;
  // The files first, so a bad one is reported without a master.
  const TopicMap map = read_topic_map(opt.map);
  LiveConfig config;
  config.max_age = opt.max_age;
  config.start_offsets = parse_start_offsets(opt.starts, map.task, 3600.0, "an hour");
  LiveExecutor live(opt.model, map.task.features, config, ExecutorNode::fed_mask(map));
  init_ros(opt.node_name, opt.ros_arguments);
  ros::NodeHandle nh, priv("~");
  // Options not given on the command line come from the node's private parameters.
  if (!opt.max_age_given) priv.param("max_age", opt.max_age, opt.max_age);
  if (!opt.wait_start) priv.param("wait_start", opt.wait_start, false);
  if (opt.rate <= 0.0) priv.param("rate", opt.rate, 0.0);
  if (opt.tick_on.empty()) priv.param("tick_on", opt.tick_on, std::string());
  if (opt.starts.empty())
    for (const FlowSpec& f : map.task.flows) {
      double s = 0.0;
      if (priv.getParam("start/" + f.name, s)) opt.starts.push_back(f.name + "=" + number_text(s));
    }
  if (!opt.tick_on.empty()) {
    bool found = false;
    for (const TopicSource& s : map.sources) found = found || (s.kind != SourceKind::tf && s.topic == opt.tick_on);
    if (!found)
      throw ConfigError("--tick-on " + quoted_value(opt.tick_on) + ": not a topic of " + opt.map +
                        "'s sources (tf sources cannot trigger ticks)");
  }
  if (!(opt.rate >= 0.0) || !std::isfinite(opt.rate)) throw ConfigError("--rate must be a positive number of Hz");
  config.max_age = opt.max_age;
  config.start_offsets = parse_start_offsets(opt.starts, map.task, 3600.0, "an hour");
  live.configure(config);
  ExecutorNode node(live, map, opt);
  node.connect(nh);
  spin_until([&] { return node.finished(); });
}

}  // namespace seqsync::rosnode
