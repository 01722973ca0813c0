// The memory of Ipopt's option look-ups (controllers/mpc/ipopt_options_memo.h),
// on a real IpoptApplication's list.
#include <catch2/catch.hpp>

#include <coin/IpIpoptApplication.hpp>

#include "controllers/mpc/ipopt_options_memo.h"

using namespace quadsim::mpc;

TEST_CASE("option memory: a remembered Get is answered without Ipopt; a tag set while remembering is asked ever after",
          "[mpc][options]") {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", 1e-8);
  REQUIRE(app->Initialize() == Ipopt::Solve_Succeeded);
  Ipopt::OptionsList& options = *app->Options();
  OptionMemory memory;
  double value = 0.0;

  SECTION("outside a ScopedOptionMemory nothing is remembered") {
    const IpoptOptionsMemoCounts before = ipopt_options_memo_counts();
    CHECK(options.GetNumericValue("tol", value, ""));
    CHECK(options.GetNumericValue("tol", value, ""));
    CHECK(value == 1e-8);
    CHECK(ipopt_options_memo_counts().asked_ipopt == before.asked_ipopt);
    CHECK(ipopt_options_memo_counts().answered_from_memory == before.answered_from_memory);
    CHECK(memory.answers.empty());
  }

  SECTION("inside, the second Get comes from memory, with the found flag and the default alike") {
    const ScopedOptionMemory remember(&memory);
    const IpoptOptionsMemoCounts before = ipopt_options_memo_counts();
    CHECK(options.GetNumericValue("tol", value, ""));  // set by the user: true
    CHECK(value == 1e-8);
    double bound_push = 0.0;
    CHECK_FALSE(options.GetNumericValue("bound_push", bound_push, ""));  // Ipopt's default: false
    const IpoptOptionsMemoCounts asked = ipopt_options_memo_counts();
    CHECK(asked.asked_ipopt == before.asked_ipopt + 2);
    value = 0.0;
    CHECK(options.GetNumericValue("tol", value, ""));
    CHECK(value == 1e-8);
    double again = 0.0;
    CHECK_FALSE(options.GetNumericValue("bound_push", again, ""));
    CHECK(again == bound_push);
    const IpoptOptionsMemoCounts answered = ipopt_options_memo_counts();
    CHECK(answered.asked_ipopt == asked.asked_ipopt);
    CHECK(answered.answered_from_memory == asked.answered_from_memory + 2);
  }

  SECTION("a Set while remembering forgets that tag under every prefix, for good, and keeps the others") {
    {
      const ScopedOptionMemory remember(&memory);
      double max_iter_as_number = 0.0;
      options.GetNumericValue("tol", value, "");
      options.GetNumericValue("tol", value, "resto.");
      options.GetNumericValue("bound_push", max_iter_as_number, "");
      const long forgotten_before = ipopt_options_memo_counts().forgotten;
      REQUIRE(options.SetNumericValue("tol", 1e-3));
      CHECK(ipopt_options_memo_counts().forgotten == forgotten_before + 1);
      CHECK(options.GetNumericValue("tol", value, ""));
      CHECK(value == 1e-3);  // not the remembered 1e-8
      CHECK(options.GetNumericValue("tol", value, "resto."));
      CHECK(value == 1e-3);
      const IpoptOptionsMemoCounts before = ipopt_options_memo_counts();
      options.GetNumericValue("bound_push", max_iter_as_number, "");
      CHECK(ipopt_options_memo_counts().answered_from_memory == before.answered_from_memory + 1);
    }
    // In a later solve "tol" still goes to Ipopt: a value set once may be set again.
    REQUIRE(options.SetNumericValue("tol", 1e-5));  // outside: not seen, as the constructor's Sets
    const ScopedOptionMemory remember(&memory);
    CHECK(options.GetNumericValue("tol", value, ""));
    CHECK(value == 1e-5);
    CHECK(memory.unremembered_tags.count("tol") == 1);
  }
}

TEST_CASE("option memory: a Set between solves makes the memory learn its answers again", "[mpc][options]") {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetStringValue("sb", "yes");
  REQUIRE(app->Initialize() == Ipopt::Solve_Succeeded);
  Ipopt::OptionsList& options = *app->Options();
  OptionMemory memory;
  double bound_push = 0.0;
  {
    const ScopedOptionMemory remember(&memory);
    CHECK_FALSE(options.GetNumericValue("bound_push", bound_push, ""));
    CHECK_FALSE(options.GetNumericValue("bound_push", bound_push, ""));  // from memory now
  }
  REQUIRE(bound_push != 0.5);
  REQUIRE(options.SetNumericValue("bound_push", 0.5));  // between solves
  const ScopedOptionMemory remember(&memory);
  const IpoptOptionsMemoCounts before = ipopt_options_memo_counts();
  double now = 0.0;
  CHECK(options.GetNumericValue("bound_push", now, ""));  // set by the user now: true
  CHECK(now == 0.5);
  CHECK(ipopt_options_memo_counts().asked_ipopt == before.asked_ipopt + 1);
  CHECK(memory.unremembered_tags.count("bound_push") == 0);  // still remembered, with its new answer
  CHECK(options.GetNumericValue("bound_push", now, ""));
  CHECK(ipopt_options_memo_counts().answered_from_memory == before.answered_from_memory + 1);
}

TEST_CASE("option memory: an unknown option's Get throws as Ipopt's does, and nothing is remembered", "[mpc][options]") {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetStringValue("sb", "yes");
  REQUIRE(app->Initialize() == Ipopt::Solve_Succeeded);
  OptionMemory memory;
  const ScopedOptionMemory remember(&memory);
  double value = 0.0;
  CHECK_THROWS(app->Options()->GetNumericValue("no_such_option", value, ""));
  CHECK_THROWS(app->Options()->GetNumericValue("Tol", value, ""));  // Ipopt's registered names are lower-case
  CHECK(memory.answers.empty());
}

TEST_CASE("option memory: a SetIfUnset forgets its tag only when it sets it", "[mpc][options]") {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("bound_frac", 0.2);
  REQUIRE(app->Initialize() == Ipopt::Solve_Succeeded);
  Ipopt::OptionsList& options = *app->Options();
  OptionMemory memory;
  const ScopedOptionMemory remember(&memory);
  double value = 0.0;
  // Set already: nothing set, the remembered answer stands.
  CHECK(options.GetNumericValue("bound_frac", value, ""));
  const long forgotten_before = ipopt_options_memo_counts().forgotten;
  REQUIRE(options.SetNumericValueIfUnset("bound_frac", 0.3));
  CHECK(ipopt_options_memo_counts().forgotten == forgotten_before);
  const IpoptOptionsMemoCounts before = ipopt_options_memo_counts();
  CHECK(options.GetNumericValue("bound_frac", value, ""));
  CHECK(value == 0.2);
  CHECK(ipopt_options_memo_counts().answered_from_memory == before.answered_from_memory + 1);
  // Unset: Ipopt sets it through its Set, which forgets the remembered default.
  double push = 0.0;
  CHECK_FALSE(options.GetNumericValue("bound_push", push, ""));
  REQUIRE(push != 7.0);
  REQUIRE(options.SetNumericValueIfUnset("bound_push", 7.0));
  CHECK(ipopt_options_memo_counts().forgotten == forgotten_before + 1);
  CHECK(options.GetNumericValue("bound_push", push, ""));
  CHECK(push == 7.0);
  CHECK(memory.unremembered_tags.count("bound_push") == 1);
  // The same for text options.
  std::string text;
  CHECK_FALSE(options.GetStringValue("least_square_init_primal", text, ""));
  REQUIRE(text == "no");
  REQUIRE(options.SetStringValueIfUnset("least_square_init_primal", "yes"));
  CHECK(options.GetStringValue("least_square_init_primal", text, ""));
  CHECK(text == "yes");
}
