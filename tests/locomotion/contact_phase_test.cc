// The per-leg contact state machine (controllers/locomotion/contact_phase.h)
// on hand-made contact sequences at 1 kHz, fed from a real GaitScheduler the
// way LocomotionController::update_phases feeds it. Every expected event is
// pinned to the exact control step k (t = k ms) at which it must happen.
#include <catch2/catch.hpp>

#include <functional>
#include <ostream>
#include <vector>

#include "controllers/locomotion/contact_phase.h"
#include "controllers/locomotion/gait.h"

using namespace quadsim;

namespace {

constexpr LegPhase SW = LegPhase::kSwing;
constexpr LegPhase ST = LegPhase::kStance;
constexpr double kControlDt_s = 1e-3;  // 1 kHz, the simulator's control rate
// The gait clock starts half a step early, so every schedule edge falls between
// two control steps and the step of each event does not hinge on rounding.
constexpr double kClockOrigin_s = -0.5 * kControlDt_s;
// Half a step off the grid as well: the grace ends between steps 20 and 21 of a gap.
constexpr double kGrace_s = 0.0205;

// Trot and pace of thesis Table 3.2: stance 0.3 s, duty 0.6 -> cycle 0.5 s, swing 0.2 s.
// With kClockOrigin_s, trot swings FR and RL over steps [50, 250), FL and RR over [300, 500).
Gait trot() {
  Gait g;
  g.name = "trot";
  g.duty_factor = {0.6, 0.6, 0.6, 0.6};
  g.initial_phase = {0.9, 0.0, 0.0, 0.9};
  g.initial_state = {SW, ST, ST, SW};
  return g;
}

Gait pace() {
  Gait g = trot();
  g.name = "pace";
  g.initial_phase = {0.9, 0.0, 0.9, 0.0};
  g.initial_state = {SW, ST, SW, ST};
  return g;
}

double time_at(int k) { return k * kControlDt_s; }

struct Event {
  int step;
  ContactEvent kind;
  bool operator==(const Event&) const = default;
};

std::ostream& operator<<(std::ostream& os, ContactEvent e) {
  constexpr const char* kNames[] = {"none",       "lift-off",          "early touch-down", "touch-down",
                                    "lost contact", "missed touch-down", "search touch-down"};
  return os << kNames[static_cast<int>(e)];
}

std::ostream& operator<<(std::ostream& os, const Event& e) { return os << "{step " << e.step << ": " << e.kind << "}"; }

// A fixed planned foothold, so that a missed touch-down's search origin is recognisable.
const Vec3 kFoothold_W(0.3, -0.2, 0.03);
// The foot's position at step k, distinct per step so that recorded positions name their step.
Vec3 foot_at(int k) { return Vec3(0.001 * k, 0.0, 0.03); }

// One leg of the machine, stepped as the controller does: the lift-off edge is
// the schedule's stance -> swing transition since the previous step.
class LegRun {
 public:
  LegRun(const GaitScheduler& scheduler, Leg leg, ContactPhaseParams params = {})
      : scheduler_(scheduler), leg_(leg), params_(params) {}

  ContactEvent step(int k, bool contact) {
    ContactStepInput in;
    in.t_s = time_at(k);
    in.schedule = scheduler_.at(leg_, in.t_s);
    in.lift_off_due = last_scheduled_ == ST && in.schedule.phase == SW;
    in.contact = contact;
    in.p_foot_W = foot_at(k);
    in.p_foothold_W = kFoothold_W;
    last_scheduled_ = in.schedule.phase;
    const ContactEvent e = advance(state_, in, params_);
    if (e != ContactEvent::kNone) events_.push_back({k, e});
    return e;
  }

  // Steps k = first..last with contact(k).
  void run(int first, int last, const std::function<bool(int)>& contact) {
    for (int k = first; k <= last; ++k) step(k, contact(k));
  }

  // Contact exactly when the schedule is in stance: flat ground, perfect tracking.
  bool scheduled_contact(int k) const { return scheduler_.at(leg_, time_at(k)).phase == ST; }

  const ContactPhase& state() const { return state_; }
  const std::vector<Event>& events() const { return events_; }

 private:
  const GaitScheduler& scheduler_;
  Leg leg_;
  ContactPhaseParams params_;
  ContactPhase state_;
  LegPhase last_scheduled_ = ST;
  std::vector<Event> events_;
};

long count(const std::vector<Event>& events, ContactEvent kind) {
  long n = 0;
  for (const Event& e : events) n += e.kind == kind;
  return n;
}

using E = ContactEvent;

}  // namespace

TEST_CASE("contact phase: a swing that reaches its scheduled end with contact touches down there",
          "[contact-phase]") {
  const GaitScheduler scheduler(trot(), kClockOrigin_s);
  LegRun fr(scheduler, Leg::FR);
  fr.run(0, 799, [&](int k) { return fr.scheduled_contact(k); });
  // Lift-off at the first step after the edge (t = 0.0495 s); the swing of 0.1995 s ends after step 249.
  CHECK(fr.events() == std::vector<Event>{{50, E::kLiftOff}, {250, E::kTouchDown}, {550, E::kLiftOff},
                                          {750, E::kTouchDown}});
  CHECK(fr.state().phase == ST);
  CHECK(fr.state().swing_start_s == time_at(550));
  CHECK(fr.state().liftoff_W == foot_at(550));
  CHECK(fr.state().stance_foot_W == foot_at(799));  // kept current while in stance with contact
}

TEST_CASE("contact phase: early touch-down after the progress threshold, contact before it ignored",
          "[contact-phase]") {
  const GaitScheduler scheduler(trot(), kClockOrigin_s);
  // FR swings from step 50 for 0.1995 s: progress at step k is (k - 50) / 199.5.
  SECTION("default threshold 0.5: step 149 is at 0.496, step 150 at 0.501") {
    LegRun fr(scheduler, Leg::FR);
    // Contact over [0, 50), gone at lift-off, back from step 120 on (a scuff before the threshold).
    fr.run(0, 599, [](int k) { return k < 50 || k >= 120; });
    // Contact over steps 120..149 is ignored; 150 is the first step past progress 0.5. The leg then
    // stays in stance through the rest of the scheduled swing and lifts off at the next edge only.
    CHECK(fr.events() == std::vector<Event>{{50, E::kLiftOff}, {150, E::kEarlyTouchDown}, {550, E::kLiftOff}});
    CHECK(count(fr.events(), E::kEarlyTouchDown) == 1);
  }
  SECTION("threshold 0.8: contact from step 120 lands at step 210 (progress 0.802)") {
    LegRun fr(scheduler, Leg::FR, {.early_contact_progress = 0.8, .lost_contact_grace_s = kGrace_s});
    fr.run(0, 300, [](int k) { return k < 50 || k >= 120; });
    CHECK(fr.events() == std::vector<Event>{{50, E::kLiftOff}, {210, E::kEarlyTouchDown}});
  }
  SECTION("a short touch before the threshold leaves the swing alone") {
    LegRun fr(scheduler, Leg::FR);
    fr.run(0, 300, [&](int k) { return (k >= 100 && k < 140) || fr.scheduled_contact(k); });
    CHECK(fr.events() == std::vector<Event>{{50, E::kLiftOff}, {250, E::kTouchDown}});
  }
  SECTION("the landing step's foot becomes the stance point") {
    LegRun fr(scheduler, Leg::FR);
    fr.run(0, 150, [](int k) { return k < 50 || k >= 120; });
    CHECK(fr.state().phase == ST);
    CHECK_FALSE(fr.state().searching);
    CHECK(fr.state().stance_foot_W == foot_at(150));
  }
}

TEST_CASE("contact phase: lost contact in stance after the grace time; shorter gaps are not events",
          "[contact-phase]") {
  const GaitScheduler scheduler(trot(), kClockOrigin_s);
  const ContactPhaseParams params{.early_contact_progress = 0.5, .lost_contact_grace_s = kGrace_s};
  // FL is scheduled in stance over steps [0, 300). A gap starting at step 100 has lasted
  // t - 0.100 s at step k: 0.020 s at step 120 (< grace), 0.021 s at step 121 (>= grace).
  SECTION("gaps of 21 steps, twice, with one step of contact between") {
    LegRun fl(scheduler, Leg::FL, params);
    fl.run(0, 350, [](int k) { return !(k >= 100 && k <= 120) && !(k >= 122 && k <= 142); });
    CHECK(fl.events() == std::vector<Event>{{300, E::kLiftOff}});
  }
  SECTION("a gap of 22 steps starts a search at step 121, from where the foot is") {
    LegRun fl(scheduler, Leg::FL, params);
    fl.run(0, 121, [](int k) { return k < 100; });
    CHECK(fl.events() == std::vector<Event>{{121, E::kLostContact}});
    CHECK(is_lost_contact(fl.events().back().kind));
    CHECK(fl.state().phase == SW);
    CHECK(fl.state().searching);
    CHECK(fl.state().search_start_s == time_at(121));
    CHECK(fl.state().search_from_W == foot_at(121));
    CHECK(fl.state().stance_foot_W == foot_at(99));  // the last supported point
  }
  SECTION("the schedule's lift-off wins over a loss due at the same step") {
    LegRun fl(scheduler, Leg::FL, params);
    // A gap from step 279 has lasted 0.021 s at step 300, FL's lift-off step.
    fl.run(0, 320, [](int k) { return k < 279; });
    CHECK(fl.events() == std::vector<Event>{{300, E::kLiftOff}});
  }
}

TEST_CASE("contact phase: a searching foot touches down on its first contact", "[contact-phase]") {
  const GaitScheduler scheduler(trot(), kClockOrigin_s);
  const ContactPhaseParams params{.early_contact_progress = 0.5, .lost_contact_grace_s = kGrace_s};
  SECTION("lost in stance at step 121, ground found at step 130, then the schedule's lift-off") {
    LegRun fl(scheduler, Leg::FL, params);
    fl.run(0, 350, [](int k) { return k < 100 || k >= 130; });
    CHECK(fl.events() == std::vector<Event>{{121, E::kLostContact}, {130, E::kSearchTouchDown}, {300, E::kLiftOff}});
    CHECK(fl.state().phase == SW);
    CHECK_FALSE(fl.state().searching);
  }
  SECTION("a search that outlasts the next lift-off edge lands in stance and waits for the edge after") {
    LegRun fl(scheduler, Leg::FL, params);
    // Searching from step 121 past the edge at step 300; ground at step 320; next edge at step 800.
    fl.run(0, 850, [](int k) { return k < 100 || k >= 320; });
    CHECK(fl.events() == std::vector<Event>{{121, E::kLostContact}, {320, E::kSearchTouchDown}, {800, E::kLiftOff}});
  }
}

TEST_CASE("contact phase: a swing that ends without contact searches below the foothold", "[contact-phase]") {
  const GaitScheduler scheduler(trot(), kClockOrigin_s);
  LegRun fr(scheduler, Leg::FR);
  // The ground is lower than planned: no contact from lift-off until step 270.
  fr.run(0, 250, [](int k) { return k < 50; });
  CHECK(fr.events() == std::vector<Event>{{50, E::kLiftOff}, {250, E::kMissedTouchDown}});
  CHECK_FALSE(is_lost_contact(E::kMissedTouchDown));  // late: it may yet find the ground
  CHECK(fr.state().searching);
  CHECK(fr.state().search_start_s == time_at(250));
  CHECK(fr.state().search_from_W == kFoothold_W);
  fr.run(251, 600, [](int k) { return k >= 270; });
  CHECK(fr.events() == std::vector<Event>{{50, E::kLiftOff}, {250, E::kMissedTouchDown},
                                          {270, E::kSearchTouchDown}, {550, E::kLiftOff}});
  CHECK(count(fr.events(), E::kEarlyTouchDown) == 0);
}

TEST_CASE("contact phase: after an in-phase gait change the legs follow the new schedule", "[contact-phase]") {
  GaitScheduler scheduler(trot(), kClockOrigin_s);
  // Trot swings FR+RL over [50, 250) and FL+RR over [300, 500); pace pairs FR+RR and FL+RL.
  // Requested at step 100, the switch waits for trot's all-stance window at t = 0.2495 s
  // (between steps 249 and 250). Pace's clock starts there, at phase 0 of its cycle, where all
  // four legs stand until FR+RR lift off 0.05 s later: under pace FR+RR swing over [300, 500)
  // and FL+RL over [550, 750). So FR swings again right after landing, and FL waits a cycle.
  constexpr int kLastStep = 799;  // before the next lift-off of FR and RR, at step 800
  SECTION("with the change to pace at step 100") {
    scheduler.request(pace(), time_at(100));
    REQUIRE(scheduler.switch_time());
    CHECK(*scheduler.switch_time() > time_at(249));
    CHECK(*scheduler.switch_time() < time_at(250));
    PerLeg<std::vector<Event>> events;
    for (Leg leg : kAllLegs) {
      LegRun run(scheduler, leg);
      run.run(0, kLastStep, [&](int k) { return run.scheduled_contact(k); });
      events[index(leg)] = run.events();
    }
    CHECK(events[index(Leg::FR)] == std::vector<Event>{{50, E::kLiftOff}, {250, E::kTouchDown},
                                                       {300, E::kLiftOff}, {500, E::kTouchDown}});
    CHECK(events[index(Leg::FL)] == std::vector<Event>{{550, E::kLiftOff}, {750, E::kTouchDown}});
    CHECK(events[index(Leg::RR)] == std::vector<Event>{{300, E::kLiftOff}, {500, E::kTouchDown}});
    CHECK(events[index(Leg::RL)] == std::vector<Event>{{50, E::kLiftOff}, {250, E::kTouchDown},
                                                       {550, E::kLiftOff}, {750, E::kTouchDown}});
  }
  SECTION("without it, FR and FL keep trotting") {
    LegRun fr(scheduler, Leg::FR), fl(scheduler, Leg::FL);
    fr.run(0, kLastStep, [&](int k) { return fr.scheduled_contact(k); });
    fl.run(0, kLastStep, [&](int k) { return fl.scheduled_contact(k); });
    CHECK(fr.events() == std::vector<Event>{{50, E::kLiftOff}, {250, E::kTouchDown},
                                            {550, E::kLiftOff}, {750, E::kTouchDown}});
    CHECK(fl.events() == std::vector<Event>{{300, E::kLiftOff}, {500, E::kTouchDown}});
  }
}

TEST_CASE("contact phase: a touch-down tolerance makes contact near the scheduled end nominal", "[contact-phase]") {
  const GaitScheduler scheduler(trot(), kClockOrigin_s);
  // FR swings from step 50 and is due down at t = 0.2495 s (between steps 249 and 250).
  constexpr double kTolerance_s = 0.0100;  // nominal window (0.2395, 0.2595) s: steps 240..259
  const ContactPhaseParams params{.early_contact_progress = 0.5, .lost_contact_grace_s = kGrace_s,
                                  .touchdown_tolerance_s = kTolerance_s};
  SECTION("contact at step 240, inside the window before the end: nominal, 9.5 ms early") {
    LegRun fr(scheduler, Leg::FR, params);
    fr.run(0, 300, [](int k) { return k < 50 || k >= 240; });
    CHECK(fr.events() == std::vector<Event>{{50, E::kLiftOff}, {240, E::kTouchDown}});
    CHECK(fr.state().touchdown_error_s == Approx(-0.0095));
  }
  SECTION("contact at step 239, just before the window: early") {
    LegRun fr(scheduler, Leg::FR, params);
    fr.run(0, 300, [](int k) { return k < 50 || k >= 239; });
    CHECK(fr.events() == std::vector<Event>{{50, E::kLiftOff}, {239, E::kEarlyTouchDown}});
    CHECK(fr.state().touchdown_error_s == Approx(-0.0105));
  }
  SECTION("contact at step 259, late inside the window: nominal, 9.5 ms late") {
    LegRun fr(scheduler, Leg::FR, params);
    fr.run(0, 300, [](int k) { return k < 50 || k >= 259; });
    CHECK(fr.events() == std::vector<Event>{{50, E::kLiftOff}, {259, E::kTouchDown}});
    CHECK(fr.state().touchdown_error_s == Approx(0.0095));
  }
  SECTION("no contact by step 260: missed (a search), and the ground found later counts its lateness") {
    LegRun fr(scheduler, Leg::FR, params);
    fr.run(0, 300, [](int k) { return k < 50 || k >= 280; });
    CHECK(fr.events() ==
          std::vector<Event>{{50, E::kLiftOff}, {260, E::kMissedTouchDown}, {280, E::kSearchTouchDown}});
    CHECK(fr.state().touchdown_error_s == Approx(0.0305));
  }
  SECTION("a search begun in stance has no schedule to be late for") {
    LegRun fl(scheduler, Leg::FL, params);
    fl.run(0, 140, [](int k) { return k < 100 || k >= 130; });  // FL in stance over [0, 300)
    CHECK(fl.events() == std::vector<Event>{{121, E::kLostContact}, {130, E::kSearchTouchDown}});
    CHECK(fl.state().touchdown_error_s == 0.0);
    CHECK_FALSE(fl.state().scheduled_touchdown_s.has_value());
  }
}

TEST_CASE("contact phase: a late foot is lost only if its search finds no ground in lost_after_search_s",
          "[contact-phase]") {
  const GaitScheduler scheduler(trot(), kClockOrigin_s);
  // FR is due down at t = 0.2495 s; with 10 ms of tolerance it is missed at step 260, and
  // its search has lasted 0.040 s (lost_after_search_s) at step 300.
  const ContactPhaseParams params{.early_contact_progress = 0.5, .lost_contact_grace_s = kGrace_s,
                                  .touchdown_tolerance_s = 0.0100, .lost_after_search_s = 0.040};
  SECTION("ground at step 299: late by 49.5 ms, never lost") {
    LegRun fr(scheduler, Leg::FR, params);
    fr.run(0, 320, [](int k) { return k < 50 || k >= 299; });
    CHECK(fr.events() ==
          std::vector<Event>{{50, E::kLiftOff}, {260, E::kMissedTouchDown}, {299, E::kSearchTouchDown}});
    CHECK(fr.state().touchdown_error_s == Approx(0.0495));
  }
  SECTION("no ground by step 300: lost once, then found at step 320") {
    LegRun fr(scheduler, Leg::FR, params);
    fr.run(0, 340, [](int k) { return k < 50 || k >= 320; });
    CHECK(fr.events() == std::vector<Event>{{50, E::kLiftOff}, {260, E::kMissedTouchDown},
                                            {300, E::kGroundNotFound}, {320, E::kSearchTouchDown}});
    CHECK(is_lost_contact(E::kGroundNotFound));
    CHECK(fr.state().touchdown_error_s == Approx(0.0705));
  }
  SECTION("a search begun in stance was counted when it began, and is not counted again") {
    LegRun fl(scheduler, Leg::FL, params);
    fl.run(0, 200, [](int k) { return k < 100; });  // FL in stance over [0, 300)
    CHECK(fl.events() == std::vector<Event>{{121, E::kLostContact}});
  }
}

TEST_CASE("contact phase: a stance leg that has not touched the ground since the start is landing, not lost",
          "[contact-phase]") {
  const GaitScheduler scheduler(trot(), kClockOrigin_s);
  const ContactPhaseParams params{.early_contact_progress = 0.5, .lost_contact_grace_s = kGrace_s};
  // FL is scheduled in stance over steps [0, 300): dropped from above, it first touches at step 60.
  LegRun fl(scheduler, Leg::FL, params);
  fl.run(0, 99, [](int k) { return k >= 60; });
  CHECK(fl.events().empty());
  CHECK_FALSE(fl.state().searching);
  CHECK(fl.state().landed);
  // Landed, the same gap as in stance later is a loss after the grace time.
  fl.run(100, 121, [](int) { return false; });
  CHECK(fl.events() == std::vector<Event>{{121, E::kLostContact}});
}
