// Outcome rules of the two scenes.
#include "seqsync/sim/outcome.hpp"

#include <cmath>
#include <cstdio>

namespace seqsync::sim {

const char* to_string(OutcomeStatus s) {
  switch (s) {
    case OutcomeStatus::pending:
      return "pending";
    case OutcomeStatus::success:
      return "success";
    case OutcomeStatus::failure:
      return "failure";
  }
  return "?";
}

const char* to_string(FailureReason r) {
  switch (r) {
    case FailureReason::none:
      return "none";
    case FailureReason::dropped_on_floor:
      return "dropped_on_floor";
    case FailureReason::left_on_table:
      return "left_on_table";
    case FailureReason::outside_drawer:
      return "outside_drawer";
    case FailureReason::arm_stuck:
      return "arm_stuck";
    case FailureReason::timeout:
      return "timeout";
    case FailureReason::order_violated:
      return "order_violated";
    case FailureReason::sim_error:
      return "sim_error";
  }
  return "?";
}

namespace {
std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), fmt, a, b, c);
  return buf;
}
}  // namespace

// ---- box picking ----

BoxOutcomeRules::BoxOutcomeRules(const BoxOutcomeConfig& config, const Eigen::Vector3d& start,
                                 const Eigen::Vector3d& drawer_min, const Eigen::Vector3d& drawer_max, double timeout,
                                 const std::array<std::string, 2>& arm_names)
    : config_(config),
      start_(start),
      drawer_min_(drawer_min),
      drawer_max_(drawer_max),
      timeout_(timeout),
      arm_names_(arm_names) {}

void BoxOutcomeRules::decide(OutcomeStatus s, FailureReason r, double t, std::string detail) {
  outcome_.status = s;
  outcome_.reason = r;
  outcome_.time = t;
  outcome_.detail = std::move(detail);
}

const Outcome& BoxOutcomeRules::observe(const BoxObservation& o) {
  if (outcome_.decided()) return outcome_;
  if (o.box.z() > start_.z() + config_.lifted_height) lifted_ = true;
  if (o.on_floor) {
    decide(OutcomeStatus::failure, FailureReason::dropped_on_floor, o.t,
           format("the box fell on the floor at x = %.2f, y = %.2f m", o.box.x(), o.box.y()));
    return outcome_;
  }
  for (int a = 0; a < 2; ++a) {
    if (o.tracking_error[a] > config_.stuck_error) {
      if (stuck_since_[a] < 0.0) stuck_since_[a] = o.t;
      if (o.t - stuck_since_[a] >= config_.stuck_time) {
        decide(OutcomeStatus::failure, FailureReason::arm_stuck, o.t,
               "the " + arm_names_[a] +
                   format(" hand stayed %.2f m from its commanded position for %.1f s", o.tracking_error[a],
                          config_.stuck_time));
        return outcome_;
      }
    } else {
      stuck_since_[a] = -1.0;
    }
  }
  const bool resting = !o.held && o.speed < config_.rest_speed && o.angular_speed < config_.rest_angular_speed;
  if (!resting) {
    rest_since_ = -1.0;
  } else {
    if (rest_since_ < 0.0) rest_since_ = o.t;
    if (o.t - rest_since_ >= config_.rest_time) {
      const bool inside = o.box.x() > drawer_min_.x() && o.box.x() < drawer_max_.x() && o.box.y() > drawer_min_.y() &&
                          o.box.y() < drawer_max_.y() && o.box.z() > drawer_min_.z() && o.box.z() < drawer_max_.z();
      if (inside) {
        decide(OutcomeStatus::success, FailureReason::none, o.t, "the box rests in the drawer");
        return outcome_;
      }
      if (o.on_table && lifted_) {
        decide(OutcomeStatus::failure, FailureReason::left_on_table, o.t,
               format("the box fell back on the table at x = %.2f, y = %.2f m", o.box.x(), o.box.y()));
        return outcome_;
      }
      if (!o.on_table) {
        decide(OutcomeStatus::failure, FailureReason::outside_drawer, o.t,
               format("the box came to rest outside the drawer at x = %.2f, y = %.2f, z = %.2f m", o.box.x(), o.box.y(),
                      o.box.z()));
        return outcome_;
      }
      // Still at its start on the table: nothing decided yet.
    }
  }
  if (o.t >= timeout_) {
    decide(OutcomeStatus::failure, FailureReason::timeout, o.t,
           o.held ? format("the box was still held after %.1f s", timeout_)
                  : format("the box was not in the drawer after %.1f s", timeout_));
  }
  return outcome_;
}

// ---- simple task ----

SimpleMp simple_mp(const std::string& name) {
  if (name == "Init") return SimpleMp::Init;
  if (name == "FrontOfChest") return SimpleMp::FrontOfChest;
  if (name == "AboveHead") return SimpleMp::AboveHead;
  if (name == "Sideways") return SimpleMp::Sideways;
  return SimpleMp::other;
}

namespace {
const char* const kHand[2] = {"left", "right"};
const char* const kMp[5] = {"Init", "FrontOfChest", "AboveHead", "Sideways", "an unknown MP"};
}  // namespace

SimpleOutcomeRules::SimpleOutcomeRules(const SimpleOutcomeConfig& config, double timeout)
    : config_(config), timeout_(timeout) {}

void SimpleOutcomeRules::violate(double t, std::string detail) {
  outcome_.status = OutcomeStatus::failure;
  outcome_.reason = FailureReason::order_violated;
  outcome_.time = t;
  outcome_.detail = std::move(detail);
}

const Outcome& SimpleOutcomeRules::observe(const SimpleObservation& o) {
  if (outcome_.decided()) return outcome_;
  for (int c = 0; c < 2; ++c) {
    const int other = 1 - c;
    const SimpleMp mp = o.mp[c];
    if (mp != last_[c]) {
      const int expected = static_cast<int>(last_[c]) + 1;
      if (static_cast<int>(mp) != expected) {
        violate(o.t, std::string("the ") + kHand[c] + " hand went from " + kMp[static_cast<int>(last_[c])] + " to " +
                         kMp[static_cast<int>(mp)]);
        return outcome_;
      }
      if (mp == SimpleMp::AboveHead) {
        if (!chest_reached_[other]) {
          violate(o.t, std::string("the ") + kHand[c] + " hand started AboveHead before the " + kHand[other] +
                           " hand had reached FrontOfChest");
          return outcome_;
        }
        above_at_[c] = o.t;
      }
      if (mp == SimpleMp::Sideways) {
        if (c == 0 && sideways_at_[1] < 0.0) {
          violate(o.t, "the left hand went Sideways before the right hand");
          return outcome_;
        }
        sideways_at_[c] = o.t;
      }
      last_[c] = mp;
    }
    if (mp == SimpleMp::FrontOfChest && o.reached[c]) chest_reached_[c] = true;
  }
  for (int c = 0; c < 2; ++c) {
    const int other = 1 - c;
    if (above_at_[c] >= 0.0 && above_at_[other] < 0.0 && o.t - above_at_[c] > config_.sync_tolerance) {
      violate(o.t, std::string("the ") + kHand[c] + " hand started AboveHead more than " +
                       format("%.2f s", config_.sync_tolerance) + " before the " + kHand[other] + " hand");
      return outcome_;
    }
  }
  if (above_at_[0] >= 0.0 && above_at_[1] >= 0.0 && std::abs(above_at_[0] - above_at_[1]) > config_.sync_tolerance) {
    violate(o.t, format("the hands started AboveHead %.2f s apart", std::abs(above_at_[0] - above_at_[1])));
    return outcome_;
  }
  if (o.mp[0] == SimpleMp::Sideways && o.mp[1] == SimpleMp::Sideways && o.reached[0] && o.reached[1]) {
    outcome_.status = OutcomeStatus::success;
    outcome_.time = o.t;
    outcome_.detail = "both hands reached Sideways in the demonstrated order";
    return outcome_;
  }
  if (o.t >= timeout_) {
    outcome_.status = OutcomeStatus::failure;
    outcome_.reason = FailureReason::timeout;
    outcome_.time = o.t;
    outcome_.detail = format("the hands had not both reached Sideways after %.1f s", timeout_);
  }
  return outcome_;
}

}  // namespace seqsync::sim
