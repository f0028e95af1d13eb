// The ROS-free core of `import rosbag`: streams, resampling against hand-computed interpolation,
// gaps, tf chains against transforms composed by hand and with Eigen's Isometry3d, the script's
// line format, and one bag's demonstration with the errors a user meets (bags built in memory).
#include "seqsync/ros/bag_import.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "seqsync/data/error.hpp"

namespace seqsync {
namespace {

constexpr std::int64_t kSec = 1000000000;

Eigen::MatrixXd row(std::initializer_list<double> v) {
  Eigen::MatrixXd m(1, static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) m(0, i++) = x;
  return m;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

TEST(BagImportTest, StreamsAreSortedAndALaterMessageReplacesOneAtTheSameStamp) {
  const Stream s = make_stream("/x", {30, 10, 20, 10}, row({3, 1, 2, 9}), Interpolation::linear);
  EXPECT_EQ(s.stamps, (std::vector<std::int64_t>{10, 20, 30}));
  EXPECT_EQ(s.values(0, 0), 9);  // the later message at stamp 10
  EXPECT_EQ(s.values(0, 1), 2);
  EXPECT_EQ(s.values(0, 2), 3);
}

TEST(BagImportTest, PoseQuaternionsAreNormalisedAndSignContinuous) {
  Eigen::MatrixXd v(7, 2);
  v.col(0) << 0, 0, 0, 2, 0, 0, 0;   // 2 * identity
  v.col(1) << 0, 0, 0, -1, 0, 0, 0;  // -identity: the same rotation, the other sign
  const Stream s = make_stream("/p", {0, 1}, v, Interpolation::pose);
  EXPECT_DOUBLE_EQ(s.values(3, 0), 1.0);
  EXPECT_DOUBLE_EQ(s.values(3, 1), 1.0);
}

TEST(BagImportTest, SampleGridIsInclusiveOfTheEnd) {
  const std::vector<std::int64_t> grid = sample_grid(kSec, 2 * kSec, 4.0);
  EXPECT_EQ(grid, (std::vector<std::int64_t>{kSec, kSec + kSec / 4, kSec + kSec / 2, kSec + 3 * kSec / 4, 2 * kSec}));
  // 3 Hz: 1/3 s steps rounded to the nanosecond; 1 s is not a multiple, so the grid ends before it.
  const std::vector<std::int64_t> thirds = sample_grid(0, kSec, 3.0);
  EXPECT_EQ(thirds, (std::vector<std::int64_t>{0, 333333333, 666666667, kSec}));
  // An end a nanosecond short of a sample time counts as at it (stamps rounded from seconds); 2 us does not.
  EXPECT_EQ(sample_grid(0, kSec - 1, 2.0), (std::vector<std::int64_t>{0, kSec / 2, kSec}));
  EXPECT_EQ(sample_grid(0, kSec - 2 * kHoldToleranceNs, 2.0), (std::vector<std::int64_t>{0, kSec / 2}));
}

TEST(BagImportTest, LinearResamplingMatchesHandComputedValues) {
  const Stream s = make_stream("/x", {0, 10, 30}, row({0, 1, 5}), Interpolation::linear);
  const Eigen::MatrixXd r = resample(s, {0, 5, 10, 20, 25, 30});
  // Between (10, 1) and (30, 5) the slope is 0.2 per ns: 20 -> 3, 25 -> 4.
  const std::vector<double> expected = {0, 0.5, 1, 3, 4, 5};
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_DOUBLE_EQ(r(0, static_cast<Eigen::Index>(i)), expected[i]) << i;
}

TEST(BagImportTest, HoldKeepsTheLastValueAndCountsAMessageJustAfterTheSampleAsAtIt) {
  const Stream s = make_stream("/c", {0, 10 * kSec / 100, 20 * kSec / 100}, row({0, 1, 0}), Interpolation::hold);
  const std::int64_t t10 = 10 * kSec / 100;
  const Eigen::MatrixXd r =
      resample(s, {0, t10 - 2 * kHoldToleranceNs, t10 - kHoldToleranceNs / 2, t10, t10 + 7, 2 * t10});
  EXPECT_EQ(r(0, 0), 0);
  EXPECT_EQ(r(0, 1), 0);  // 2 us before the switch
  EXPECT_EQ(r(0, 2), 1);  // 0.5 us before it: within the tolerance
  EXPECT_EQ(r(0, 3), 1);
  EXPECT_EQ(r(0, 4), 1);
  EXPECT_EQ(r(0, 5), 0);
}

TEST(BagImportTest, PosesAreSlerpedBetweenSamples) {
  Eigen::MatrixXd v(7, 2);
  const double h = std::sqrt(0.5);
  v.col(0) << 0, 0, 0, 1, 0, 0, 0;
  v.col(1) << 2, 4, 6, h, 0, 0, h;  // 90 degrees about z
  const Stream s = make_stream("/p", {0, 100}, v, Interpolation::pose);
  const Eigen::MatrixXd r = resample(s, {50});
  EXPECT_DOUBLE_EQ(r(0, 0), 1);
  EXPECT_DOUBLE_EQ(r(1, 0), 2);
  EXPECT_DOUBLE_EQ(r(2, 0), 3);
  // Halfway: 45 degrees about z, (cos 22.5, 0, 0, sin 22.5).
  EXPECT_NEAR(r(3, 0), std::cos(M_PI / 8), 1e-12);
  EXPECT_NEAR(r(4, 0), 0, 1e-12);
  EXPECT_NEAR(r(5, 0), 0, 1e-12);
  EXPECT_NEAR(r(6, 0), std::sin(M_PI / 8), 1e-12);
}

TEST(BagImportTest, GapsLongerThanTheLimitAreFoundWithinTheRange) {
  const Stream s = make_stream("/x", {0, kSec / 10, 9 * kSec / 10, kSec}, row({0, 1, 2, 3}), Interpolation::linear);
  const std::optional<Gap> gap = find_gap(s, 0, kSec, kSec / 4);
  ASSERT_TRUE(gap.has_value());
  EXPECT_EQ(gap->after, kSec / 10);
  EXPECT_EQ(gap->length, 8 * kSec / 10);
  EXPECT_FALSE(find_gap(s, 0, kSec, kSec).has_value());                    // a longer limit
  EXPECT_FALSE(find_gap(s, 95 * kSec / 100, kSec, kSec / 4).has_value());  // the gap is before the range
  EXPECT_TRUE(find_gap(s, 0, kSec / 10, kSec / 4).has_value());            // it starts at the range's end
}

// world -> base: static, 1 m along x and 90 degrees about z; base -> hand: 1 m along y, identity.
std::vector<BagMessage> two_link_tf(int samples) {
  const double h = std::sqrt(0.5);
  std::vector<BagMessage> out;
  BagMessage st;
  st.topic = "/tf_static";
  st.type = "tf2_msgs/TFMessage";
  st.receive = 5;
  BagTransform base;
  base.stamp = 5;
  base.parent = "world";
  base.child = "base";
  base.pose << 1, 0, 0, h, 0, 0, h;
  st.transforms.push_back(base);
  out.push_back(st);
  for (int i = 0; i < samples; ++i) {
    BagMessage m;
    m.topic = "/tf";
    m.type = "tf2_msgs/TFMessage";
    m.receive = i * kSec / 10;
    BagTransform hand;
    hand.stamp = m.receive;
    hand.parent = "base";
    hand.child = "hand";
    hand.pose << 0, 1 + 0.1 * i, 0, 1, 0, 0, 0;
    m.transforms.push_back(hand);
    BagTransform other;
    other.stamp = m.receive;
    other.parent = "world";
    other.child = "other";
    other.pose << 0, 0, 2, 1, 0, 0, 0;
    m.transforms.push_back(other);
    out.push_back(m);
  }
  return out;
}

TEST(BagImportTest, TfChainsComposeThroughIntermediateFrames) {
  const TfTree tree = build_tf_tree(two_link_tf(3), "/tf_static", "run.bag");
  EXPECT_EQ(tree.frames, (std::vector<std::string>{"base", "hand", "other", "world"}));
  const std::vector<TfLink> chain = tf_chain(tree, "world", "hand", "run.bag");
  ASSERT_EQ(chain.size(), 2u);
  const Eigen::MatrixXd p = chain_poses(tree, chain, {0, kSec / 10});
  // By hand: world_p_hand = (1, 0, 0) + Rz(90) (0, 1, 0) = (1, 0, 0) + (-1, 0, 0) = (0, 0, 0) at t = 0,
  // and (1, 0, 0) + Rz(90) (0, 1.1, 0) = (-0.1, 0, 0) at t = 0.1; the rotation is Rz(90).
  EXPECT_NEAR(p(0, 0), 0, 1e-12);
  EXPECT_NEAR(p(1, 0), 0, 1e-12);
  EXPECT_NEAR(p(0, 1), -0.1, 1e-12);
  EXPECT_NEAR(p(1, 1), 0, 1e-12);
  EXPECT_NEAR(std::abs(p(3, 0)), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(std::abs(p(6, 0)), std::sqrt(0.5), 1e-12);

  // hand's pose in `other` (up from other to world, down to hand), against Eigen's Isometry3d.
  const Eigen::MatrixXd q = chain_poses(tree, tf_chain(tree, "other", "hand", "run.bag"), {kSec / 10});
  Eigen::Isometry3d world_base = Eigen::Translation3d(1, 0, 0) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  Eigen::Isometry3d base_hand(Eigen::Translation3d(0, 1.1, 0));
  Eigen::Isometry3d world_other(Eigen::Translation3d(0, 0, 2));
  const Eigen::Isometry3d other_hand = world_other.inverse() * world_base * base_hand;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(q(k, 0), other_hand.translation()[k], 1e-12) << k;
  const Eigen::Quaterniond expected(other_hand.rotation());
  const Eigen::Quaterniond got(q(3, 0), q(4, 0), q(5, 0), q(6, 0));
  EXPECT_NEAR(std::abs(expected.dot(got)), 1.0, 1e-12);

  // The inverse chain: world in hand.
  const Eigen::MatrixXd r = chain_poses(tree, tf_chain(tree, "hand", "world", "run.bag"), {kSec / 10});
  const Eigen::Isometry3d hand_world = (world_base * base_hand).inverse();
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(r(k, 0), hand_world.translation()[k], 1e-12) << k;
}

TEST(BagImportTest, UnknownFramesAndTwoParentsAreErrors) {
  const TfTree tree = build_tf_tree(two_link_tf(2), "/tf_static", "run.bag");
  EXPECT_EQ(error_of([&] { tf_chain(tree, "world", "hnd", "run.bag"); }),
            "run.bag: /tf: unknown frame 'hnd' (frames seen in /tf and /tf_static: base, hand, other, world)");
  std::vector<BagMessage> ms = two_link_tf(2);
  ms[1].transforms[0].parent = "other";  // hand's parent: other, then base
  EXPECT_EQ(error_of([&] { build_tf_tree(ms, "/tf_static", "run.bag"); }),
            "run.bag: /tf: frame 'hand' has two parents ('other' and 'base'); tf frames form a tree");
}

TEST(BagImportTest, LineFormatRoundTripsValuesExactlyWithNonFiniteOnes) {
  BagMessage m;
  m.topic = "/box/pose";
  m.type = "geometry_msgs/PoseStamped";
  m.receive = 1234567890123;
  m.has_header = true;
  m.stamp = 1234567890000;
  m.frame = "world";
  m.values = {0.1, -1e-300, std::numeric_limits<double>::quiet_NaN(), 1.0 / 3.0,
              1,   0,       std::numeric_limits<double>::infinity()};
  const std::string text = "{\"topics\": {\"/box/pose\": \"geometry_msgs/PoseStamped\"}}\n" + bag_lines({m});
  const BagContents c = parse_bag_lines(text, "run.bag");
  EXPECT_EQ(c.topic_types.at("/box/pose"), "geometry_msgs/PoseStamped");
  ASSERT_EQ(c.messages.size(), 1u);
  const BagMessage& back = c.messages[0];
  EXPECT_EQ(back.receive, m.receive);
  EXPECT_EQ(back.stamp, m.stamp);
  EXPECT_EQ(back.frame, "world");
  EXPECT_EQ(back.values[0], 0.1);
  EXPECT_EQ(back.values[1], -1e-300);
  EXPECT_TRUE(std::isnan(back.values[2]));
  EXPECT_EQ(back.values[3], 1.0 / 3.0);
  EXPECT_EQ(back.values[6], std::numeric_limits<double>::infinity());
  EXPECT_NE(error_of([] { parse_bag_lines("not json\n", "run.bag"); }).find("run.bag: bag script output line 1"),
            std::string::npos);
  // Times beyond ROS's (unsigned 32-bit seconds) are refused, so stamp differences cannot overflow.
  const std::string huge =
      "{\"topics\": {}}\n{\"topic\": \"/c\", \"type\": \"std_msgs/Bool\", \"b\": 9223372036854775807, \"v\": [1]}\n";
  EXPECT_EQ(error_of([&] { parse_bag_lines(huge, "run.bag"); }),
            "run.bag: bag script output line 2: \"b\" is not a ROS time");
  const std::string negative =
      "{\"topics\": {}}\n{\"topic\": \"/c\", \"type\": \"std_msgs/Bool\", \"b\": -5, \"v\": [1]}\n";
  EXPECT_EQ(error_of([&] { parse_bag_lines(negative, "run.bag"); }),
            "run.bag: bag script output line 2: \"b\" is not a ROS time");
}

// ---- one bag's demonstration ----

TopicMap small_map() {
  return parse_topic_map(R"({
    "format": "seqsync-topic-map", "version": 1,
    "task": {"name": "t", "rate_hz": 10,
             "features": ["arm.x", "arm.y", "arm.z", "box.x", "box.y", "box.z", "arm.contact", "arm.j0"],
             "flows": [{"name": "arm", "controls": ["arm.x", "arm.y", "arm.z", "arm.j0"], "contacts": ["arm.contact"]}]},
    "sources": [
      {"features": ["arm.x", "arm.y", "arm.z"], "tf": {"parent": "world", "child": "hand"}},
      {"features": ["box.x", "box.y", "box.z"], "topic": "/box/pose", "type": "geometry_msgs/PoseStamped"},
      {"features": ["arm.contact"], "topic": "/arm/contact", "type": "std_msgs/Bool"},
      {"features": ["arm.j0"], "topic": "/arm/joint_states", "type": "sensor_msgs/JointState", "joints": ["shoulder"]}
    ],
    "labels": {"arm": "/seqsync/arm/label"}
  })",
                         "map.json");
}

// A bag of `seconds` at 10 Hz (samples at 0.1 s steps from 100 s), box samples skipped in [skip_from, skip_to).
BagContents small_bag(int samples, int skip_from = -1, int skip_to = -1) {
  BagContents c;
  c.topic_types = {{"/tf", "tf2_msgs/TFMessage"},
                   {"/tf_static", "tf2_msgs/TFMessage"},
                   {"/box/pose", "geometry_msgs/PoseStamped"},
                   {"/arm/contact", "std_msgs/Bool"},
                   {"/arm/joint_states", "sensor_msgs/JointState"},
                   {"/seqsync/arm/label", "std_msgs/String"}};
  c.messages = two_link_tf(samples);
  for (BagMessage& m : c.messages) {
    m.receive += 100 * kSec;
    for (BagTransform& t : m.transforms) t.stamp += 100 * kSec;
  }
  for (int i = 0; i < samples; ++i) {
    const std::int64_t t = 100 * kSec + i * kSec / 10;
    if (i < skip_from || i >= skip_to) {
      BagMessage box;
      box.topic = "/box/pose";
      box.type = "geometry_msgs/PoseStamped";
      box.receive = t + 3;  // received a little after its stamp: the header stamp counts
      box.has_header = true;
      box.stamp = t;
      box.frame = "world";
      box.values = {static_cast<double>(i), 0, 0, 1, 0, 0, 0};
      c.messages.push_back(box);
    }
    BagMessage contact;
    contact.topic = "/arm/contact";
    contact.type = "std_msgs/Bool";
    contact.receive = t;
    contact.values = {i >= samples / 2 ? 1.0 : 0.0};
    c.messages.push_back(contact);
    BagMessage js;
    js.topic = "/arm/joint_states";
    js.type = "sensor_msgs/JointState";
    js.receive = t;
    js.has_header = true;
    js.stamp = t;
    js.names = {"elbow", "shoulder"};
    js.values = {7.0, 0.5 * i};
    c.messages.push_back(js);
    if (i == 0 || i == samples / 2) {
      BagMessage label;
      label.topic = "/seqsync/arm/label";
      label.type = "std_msgs/String";
      label.receive = t;
      label.text = i == 0 ? "Reach" : "Lift";
      c.messages.push_back(label);
    }
  }
  return c;
}

TEST(BagImportTest, ABagBecomesADemonstrationOnTheSampleGrid) {
  const TopicMap map = small_map();
  const ParsedDemo d = demo_from_bag(map, small_bag(10), "some/run_03.bag", {});
  const Demonstration& demo = d.demo;
  EXPECT_EQ(demo.name, "run_03.csv");
  ASSERT_EQ(demo.num_samples(), 10);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(demo.t[i], i / 10.0);
    EXPECT_NEAR(demo.F(0, i), -0.1 * i, 1e-12);       // the tf chain of the two-link test
    EXPECT_EQ(demo.F(3, i), static_cast<double>(i));  // box.x: exact at the samples
    EXPECT_EQ(demo.F(6, i), i >= 5 ? 1.0 : 0.0);      // the contact
    EXPECT_EQ(demo.F(7, i), 0.5 * i);                 // shoulder, the second joint of each message
  }
  ASSERT_EQ(d.mp_names[0], (std::vector<std::string>{"Reach", "Lift"}));
  for (int i = 0; i < 10; ++i) EXPECT_EQ(demo.labels[0][static_cast<size_t>(i)], i >= 5 ? 1 : 0) << i;
  // At 20 Hz the box is interpolated halfway between the samples.
  BagImportConfig fast;
  fast.rate_hz = 20;
  const Demonstration f = demo_from_bag(map, small_bag(10), "run.bag", fast).demo;
  ASSERT_EQ(f.num_samples(), 19);
  EXPECT_DOUBLE_EQ(f.F(3, 3), 1.5);
}

TEST(BagImportTest, TheRangeIsFromTheLatestStartToTheEarliestEnd) {
  BagContents c = small_bag(10);
  // The box starts 0.3 s late and ends 0.2 s early.
  std::vector<BagMessage> kept;
  for (const BagMessage& m : c.messages)
    if (m.topic != "/box/pose" || (m.stamp >= 100 * kSec + 3 * kSec / 10 && m.stamp <= 100 * kSec + 7 * kSec / 10))
      kept.push_back(m);
  c.messages = kept;
  const Demonstration d = demo_from_bag(small_map(), c, "run.bag", {}).demo;
  ASSERT_EQ(d.num_samples(), 5);
  EXPECT_EQ(d.F(3, 0), 3.0);
  EXPECT_EQ(d.F(3, 4), 7.0);
  EXPECT_EQ(d.t[4], 0.4);
  // The labels hold from the first one on (Reach at 100 s, before the range).
  EXPECT_EQ(d.labels[0][0], 0);
}

TEST(BagImportTest, BagErrorsNameTheBagTheTopicAndTheTime) {
  const TopicMap map = small_map();
  // A gap of 0.8 s in /box/pose after t = 0.2 s (the samples at 0.3 ... 0.9 s are missing).
  EXPECT_EQ(error_of([&] { demo_from_bag(map, small_bag(20, 3, 10), "run_03.bag", {}); }),
            "run_03.bag: /box/pose: no message for 0.8 s after t=0.2 s (limit 0.25 s; --fill-gaps interpolates)");
  BagImportConfig fill;
  fill.fill_gaps = true;
  const Demonstration filled = demo_from_bag(map, small_bag(20, 3, 10), "run_03.bag", fill).demo;
  EXPECT_DOUBLE_EQ(filled.F(3, 5), 5.0);  // interpolated between (0.2 s, 2) and (1.0 s, 10)

  BagContents missing = small_bag(5);
  missing.topic_types.erase("/box/pose");
  EXPECT_EQ(error_of([&] { demo_from_bag(map, missing, "run.bag", {}); }).substr(0, 54),
            "run.bag: /box/pose: no such topic in the bag (topics: ");
  BagContents wrong = small_bag(5);
  wrong.topic_types["/box/pose"] = "geometry_msgs/PointStamped";
  EXPECT_EQ(error_of([&] { demo_from_bag(map, wrong, "run.bag", {}); }),
            "run.bag: /box/pose: messages of type geometry_msgs/PointStamped, the map reads geometry_msgs/PoseStamped");
  BagContents empty = small_bag(5);
  std::erase_if(empty.messages, [](const BagMessage& m) { return m.topic == "/arm/contact"; });
  EXPECT_EQ(error_of([&] { demo_from_bag(map, empty, "run.bag", {}); }),
            "run.bag: /arm/contact: no message in the bag");

  TopicMap joint = map;
  joint.sources[3].joints = {"wrist"};
  EXPECT_EQ(error_of([&] { demo_from_bag(joint, small_bag(5), "run.bag", {}); }),
            "run.bag: /arm/joint_states: unknown joint 'wrist' (joints seen: elbow, shoulder)");
  TopicMap frame = map;
  frame.sources[0].child = "hnd";
  EXPECT_NE(
      error_of([&] { demo_from_bag(frame, small_bag(5), "run.bag", {}); }).find("run.bag: /tf: unknown frame 'hnd'"),
      std::string::npos);

  BagContents nan = small_bag(5);
  for (BagMessage& m : nan.messages)
    if (m.topic == "/box/pose" && m.stamp == 100 * kSec + 2 * kSec / 10) m.values[1] = std::nan("");
  EXPECT_EQ(error_of([&] { demo_from_bag(map, nan, "run.bag", {}); }),
            "run.bag: /box/pose: a non-finite value (NaN or infinity) at t=0.2 s");

  BagContents zero_q = small_bag(5);
  for (BagMessage& m : zero_q.messages)
    for (BagTransform& t : m.transforms)
      if (t.child == "hand" && t.stamp == 100 * kSec + 3 * kSec / 10) t.pose.tail<4>().setZero();
  EXPECT_EQ(error_of([&] { demo_from_bag(map, zero_q, "run.bag", {}); }),
            "run.bag: /tf base -> hand: a quaternion whose norm is not 1 (off by more than 0.01) at t=0.3 s: not a "
            "rotation");
  BagContents static_q = small_bag(5);
  static_q.messages[0].transforms[0].pose[3] = 2.0;
  EXPECT_EQ(error_of([&] { demo_from_bag(map, static_q, "run.bag", {}); }),
            "run.bag: /tf_static world -> base: the quaternion's norm is not 1: not a rotation");
  // A 3-feature pose's orientation is not read: a zero quaternion there is no error.
  BagContents box_q = small_bag(5);
  for (BagMessage& m : box_q.messages)
    if (m.topic == "/box/pose") std::fill(m.values.begin() + 3, m.values.end(), 0.0);
  EXPECT_NO_THROW(demo_from_bag(map, box_q, "run.bag", {}));
  // A NaN just before the range reaches the first sample through the interpolation.
  BagContents early = small_bag(10);
  for (BagMessage& m : early.messages)
    if (m.topic == "/arm/joint_states" && m.stamp == 100 * kSec) m.values[1] = std::nan("");
  std::erase_if(early.messages, [](const BagMessage& m) { return m.topic == "/box/pose" && m.stamp == 100 * kSec; });
  for (BagMessage& m : early.messages)  // the box now starts at 0.05 s, between two joint states
    if (m.topic == "/box/pose" && m.stamp == 100 * kSec + kSec / 10) {
      BagMessage first = m;
      first.stamp = 100 * kSec + kSec / 20;
      early.messages.push_back(first);
      break;
    }
  EXPECT_EQ(error_of([&] { demo_from_bag(map, early, "run.bag", {}); }),
            "run.bag: /arm/joint_states: a non-finite value (NaN or infinity) reaches the sample at t=0 s");

  BagContents frame_id = small_bag(5);
  for (BagMessage& m : frame_id.messages)
    if (m.topic == "/box/pose") m.frame = "camera";
  EXPECT_EQ(error_of([&] { demo_from_bag(map, frame_id, "run.bag", {}); }),
            "run.bag: /box/pose: the message's frame is 'camera', not the map's world_frame 'world'");

  BagContents bad_label = small_bag(5);
  for (BagMessage& m : bad_label.messages)
    if (m.topic == "/seqsync/arm/label") m.text = "reach out";
  EXPECT_EQ(error_of([&] { demo_from_bag(map, bad_label, "run.bag", {}); }),
            "run.bag: /seqsync/arm/label: label 'reach out' is not an MP name ([A-Za-z0-9_-]+)");
  EXPECT_NE(error_of([&] { demo_from_bag(map, small_bag(5), "dir/.hidden.bag", {}); }).find("not a valid name"),
            std::string::npos);
  // Ten samples at 10 Hz are fine; at 2 GHz they would be 1.8e9 samples: refused before any is made.
  BagImportConfig huge_rate;
  huge_rate.rate_hz = 1e5;
  EXPECT_NO_THROW(demo_from_bag(map, small_bag(10), "run.bag", huge_rate));
  BagContents long_bag = small_bag(10);
  for (BagMessage& m : long_bag.messages)  // the last samples 30 hours later
    if (m.receive >= 100 * kSec + 9 * kSec / 10) {
      m.receive += 30LL * 3600 * kSec;
      m.stamp += m.has_header ? 30LL * 3600 * kSec : 0;
      for (BagTransform& t : m.transforms) t.stamp += 30LL * 3600 * kSec;
    }
  BagImportConfig gaps;
  gaps.fill_gaps = true;
  gaps.rate_hz = 100;
  EXPECT_NE(
      error_of([&] { demo_from_bag(map, long_bag, "run.bag", gaps); }).find("more than 10000000 samples at 100 Hz"),
      std::string::npos);
}

TEST(BagImportTest, ConfigChecksLabelsForEveryFlowOrNoneAndCommandSources) {
  TopicMap map = small_map();
  BagImportConfig config;
  EXPECT_EQ(check(config, map), "");
  config.labels = {{"hand", "/l"}};
  EXPECT_EQ(check(config, map), "--labels: unknown flow 'hand' (the map's flows: arm)");
  config.labels = {{"arm", "/other/label"}};
  EXPECT_EQ(check(config, map), "");
  EXPECT_EQ(label_topics(map, config), (std::vector<std::string>{"/other/label"}));
  // Two flows, a label for one of them.
  map.task.flows.push_back({"box", {3}, {}});
  map.labels.push_back("");
  EXPECT_EQ(check({}, map),
            "labels for flow(s) arm but not box: a demonstration is labelled for every flow or for none "
            "(--labels FLOW=TOPIC)");
  // A command without a source.
  TopicMap cmd = small_map();
  cmd.task.flows[0].commands = {7};
  cmd.sources.pop_back();
  EXPECT_NE(check({}, cmd).find("feature 'arm.j0' (a command of flow 'arm') has no source in the map"),
            std::string::npos);
  EXPECT_EQ(import_topics(small_map(), {}), (std::vector<std::string>{"/arm/contact", "/arm/joint_states", "/box/pose",
                                                                      "/seqsync/arm/label", "/tf", "/tf_static"}));
}

}  // namespace
}  // namespace seqsync
