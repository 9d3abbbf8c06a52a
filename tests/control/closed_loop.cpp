// In-process closed loop (closed_loop.hpp).
#include "closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "echorig/world.hpp"

namespace echorig::testing {

Scenario named_scenario(const std::string& name) {
  Scenario s = default_scenario();
  s.name = name;
  if (name == "paper") {
  } else if (name == "rot30") {
    s.obstacles[0].rotation_deg = 30.0;
  } else if (name == "left") {
    s.controller.wall_side = WallSide::Left;
  } else if (name == "square") {
    s.obstacles[0].sides = 4;
    s.obstacles[0].rotation_deg = 45.0;
  } else if (name == "circle") {
    s.obstacles[0] = Obstacle{};
    s.obstacles[0].type = ObstacleType::Circle;
    s.obstacles[0].radius = 0.4;
  } else if (name == "offset") {
    s.start.x = 0.15;
  } else if (name == "rectangle") {
    s.start = Pose2{0.0, -1.5, 90.0};
    s.target.center = Vec2{0.0, 1.7};
    s.obstacles[0] = Obstacle{};
    s.obstacles[0].type = ObstacleType::Polygon;
    s.obstacles[0].points = {{-0.3, -0.7}, {0.3, -0.7}, {0.3, 0.7}, {-0.3, 0.7}};
  } else if (name == "clear") {
    s.obstacles.clear();
  } else if (name == "paper-point") {  // the paper's layout, reach the point
    s.controller.goal = Goal::Point;
    s.target.radius = s.controller.goal_tolerance;
    s.sim.stop_at_target = false;
  } else if (name == "paper-line") {  // the paper's layout, leave on the line
    s.controller.goal = Goal::Line;
  } else if (name == "box-point") {  // a wide rotated box: the area rule misses
    s.obstacles[0] = Obstacle{};
    s.obstacles[0].type = ObstacleType::Polygon;
    s.obstacles[0].points = {{-0.62, -0.05}, {0.55, -0.35}, {0.62, 0.05}, {-0.55, 0.35}};
    s.controller.goal = Goal::Point;
    s.target.center = Vec2{0.3, 1.5};
    s.target.radius = s.controller.goal_tolerance;
    s.sim.stop_at_target = false;
  } else {
    throw std::invalid_argument("unknown closed-loop scenario " + name);
  }
  return s;
}

LoopResult run_closed_loop(const Scenario& sc, const wf_params_t& p) {
  World w(sc);
  wf_state_t s;
  wf_init(&s, &p);
  LoopResult r;
  double sum = 0, sum_sq = 0;
  const double d = static_cast<double>(p.d_mm) / 1000.0;
  int stopped_ticks = 0;
  while (w.time_s() < sc.sim.duration) {
    if (sc.sim.stop_at_target && w.target_reached()) break;
    const SensorFrame f = w.sense();
    const wf_input_t in = to_core_input(f);
    wf_output_t out{};
    wf_step(&s, &p, &in, &out);
    w.set_command(ServoCommand{out.left_pulse_us, out.right_pulse_us});
    const RobotState st = w.state();
    if (std::find(r.steps_seen.begin(), r.steps_seen.end(), out.step) == r.steps_seen.end())
      r.steps_seen.push_back(out.step);
    r.events |= out.events;
    if (out.events & WF_EVENT_HIT) ++r.hits;
    if (p.goal == WF_GOAL_POINT) {
      const double ex = sc.start.x + static_cast<double>(s.x_q10) / 1024e3;
      const double ey = sc.start.y + static_cast<double>(s.y_q10) / 1024e3;
      r.est_x = ex;
      r.est_y = ey;
      r.max_odo_error = std::max(r.max_odo_error, std::hypot(ex - st.x, ey - st.y));
    }
    if ((out.events & WF_EVENT_HIT) && !r.hit) {
      r.hit = true;
      r.hit_x = st.x;
      r.hit_y = st.y;
    }
    if (out.events & WF_EVENT_LEAVE) {
      r.left_obstacle = true;
      r.leave_x = st.x;
      r.leave_y = st.y;
    }
    const double dist = w.obstacle_distance();
    r.min_distance_all = std::min(r.min_distance_all, dist);
    if (out.step == WF_STEP_FOLLOW) {
      ++r.follow_samples;
      sum += dist;
      sum_sq += (dist - d) * (dist - d);
      r.wall_min = std::min(r.wall_min, dist);
      r.wall_max = std::max(r.wall_max, dist);
    }
    r.final_step = s.step;
    stopped_ticks = s.step == WF_STEP_STOPPED ? stopped_ticks + 1 : 0;
    if (stopped_ticks > 20) break;  // stopped for good
    w.advance_control_period();
    for (const SimEvent& e : w.take_events())
      if (e.type == SimEventType::Collision) ++r.collisions;
  }
  for (const SimEvent& e : w.take_events())
    if (e.type == SimEventType::Collision) ++r.collisions;
  r.reached_target = w.target_reached();
  r.final_x = w.state().x;
  r.final_y = w.state().y;
  r.sim_time_s = w.time_s();
  r.ticks = w.tick();
  if (r.follow_samples > 0) {
    r.wall_mean = sum / r.follow_samples;
    r.wall_rms_error = std::sqrt(sum_sq / r.follow_samples);
  }
  return r;
}

}  // namespace echorig::testing
