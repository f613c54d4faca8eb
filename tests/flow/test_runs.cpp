// Runs table validation and the clogging-diagram aggregation rule.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ptv/core/error.hpp"
#include "ptv/flow/runs.hpp"

using namespace ptv::flow;

namespace {
const std::string header = "shape,W_mm,L_mm,repeat,outcome,q_g_s\n";

std::string error_of(const std::string& body) {
  try {
    parse_runs_table(header + body, "runs.csv");
  } catch (const ptv::InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Runs, ParsesRows) {
  const auto t = parse_runs_table(header + "none,25,,0,clog_exit,101.5\ncircle,25,30,1,no_clog,\n", "runs.csv");
  ASSERT_EQ(t.runs.size(), 2u);
  EXPECT_EQ(t.runs[0].shape, Shape::none);
  EXPECT_FALSE(t.runs[0].L_mm);
  EXPECT_DOUBLE_EQ(*t.runs[0].q_g_s, 101.5);
  EXPECT_EQ(t.runs[1].shape, Shape::circle);
  EXPECT_DOUBLE_EQ(*t.runs[1].L_mm, 30.0);
  EXPECT_FALSE(t.runs[1].q_g_s);
  EXPECT_EQ(t.runs[1].line, 3u);
}

TEST(Runs, ErrorsNameLineAndValue) {
  auto e = error_of("none,25,,0,no_clog,100\nsqare,25,30,0,no_clog,\n");
  EXPECT_NE(e.find(".csv:3"), std::string::npos) << e;
  EXPECT_NE(e.find("'sqare'"), std::string::npos) << e;
  e = error_of("circle,25,30,0,clogged,\n");
  EXPECT_NE(e.find(".csv:2"), std::string::npos) << e;
  EXPECT_NE(e.find("'clogged'"), std::string::npos) << e;
  EXPECT_NE(error_of("circle,25,,0,no_clog,\n").find("L_mm"), std::string::npos);    // obstacle without L
  EXPECT_NE(error_of("none,25,30,0,no_clog,\n").find("L_mm"), std::string::npos);    // L for no obstacle
  EXPECT_NE(error_of("circle,-5,30,0,no_clog,\n").find("W_mm"), std::string::npos);
  EXPECT_NE(error_of("circle,25,30,1.5,no_clog,\n").find("repeat"), std::string::npos);
  EXPECT_NE(error_of("circle,25,30,0,no_flow,50\n").find("no_flow"), std::string::npos);
  EXPECT_NE(error_of("circle,25,30,0,no_clog,abc\n").find("'abc'"), std::string::npos);
  EXPECT_NE(error_of("circle,25,30,0,no_clog,\ncircle,25,30,0,clog_exit,\n").find("duplicate"), std::string::npos);
  EXPECT_THROW(parse_runs_table("shape,W_mm,repeat,outcome\nnone,25,0,no_clog\n", "runs.csv"), ptv::InputError);
}

TEST(Runs, ConditionClogsIfAnyRepeatClogged) {
  const auto t = parse_runs_table(header +
                                      "triangle,25,30,0,no_clog,\n"
                                      "triangle,25,30,1,no_clog,\n"
                                      "triangle,25,30,2,clog_exit,\n"  // one of three -> clogging
                                      "triangle,25,40,0,no_clog,\n"
                                      "triangle,25,40,1,no_clog,\n"
                                      "triangle,25,10,0,clog_obstacle,\n"
                                      "triangle,25,10,1,clog_exit,\n"  // tie -> obstacle arch
                                      "triangle,25,0,0,no_flow,\n"
                                      "triangle,25,0,1,no_flow,\n"
                                      "none,25,inf,0,clog_exit,90\n",
                                  "runs.csv");
  const auto c = clogging_diagram(t);
  auto find = [&](Shape s, std::optional<double> L) {
    for (const auto& x : c)
      if (x.shape == s && x.L_mm == L) return x;
    ADD_FAILURE() << "condition missing";
    return ClogCondition{};
  };
  EXPECT_TRUE(find(Shape::triangle, 30.0).clogging);
  EXPECT_EQ(find(Shape::triangle, 30.0).summary, Outcome::clog_exit);
  EXPECT_EQ(find(Shape::triangle, 30.0).n_runs, 3);
  EXPECT_FALSE(find(Shape::triangle, 40.0).clogging);
  EXPECT_EQ(find(Shape::triangle, 40.0).summary, Outcome::no_clog);
  EXPECT_EQ(find(Shape::triangle, 10.0).summary, Outcome::clog_obstacle);
  EXPECT_EQ(find(Shape::triangle, 0.0).summary, Outcome::no_flow);
  EXPECT_EQ(find(Shape::none, std::nullopt).summary, Outcome::clog_exit);
  EXPECT_EQ(c.size(), 5u);
}

TEST(Wilson, PublishedValues) {
  // Newcombe (1998), Stat. Med. 17:857, Table I, method 3 (Wilson score, no continuity correction).
  struct Case { int k, n; double lo, hi; };
  for (const Case& c : {Case{81, 263, 0.2553, 0.3662}, Case{15, 148, 0.0624, 0.1605}, Case{0, 20, 0.0, 0.1611},
                        Case{1, 29, 0.0061, 0.1718}}) {
    const auto p = wilson_interval(c.k, c.n);
    EXPECT_NEAR(p.lo, c.lo, 5e-5) << c.k << "/" << c.n;
    EXPECT_NEAR(p.hi, c.hi, 5e-5) << c.k << "/" << c.n;
    EXPECT_DOUBLE_EQ(p.p, static_cast<double>(c.k) / c.n);
  }
  // All clogged: the interval ends at 1 exactly and mirrors 0/n.
  const auto all = wilson_interval(20, 20), none = wilson_interval(0, 20);
  EXPECT_EQ(all.hi, 1.0);
  EXPECT_NEAR(all.lo, 1 - none.hi, 1e-15);
  EXPECT_THROW(wilson_interval(3, 2), ptv::InputError);
  EXPECT_THROW(wilson_interval(0, 0), ptv::InputError);
}

TEST(ClogProbability, FractionsEarlyClogsAndAvalanches) {
  // bar at L 30: 3 of 5 clogged (arches formed at 0.4, 0.9 and 3.7 s after 12, 80, 700 grains out),
  // two ran to the end (censored).
  const auto t = parse_runs_table("shape,W_mm,L_mm,repeat,outcome,q_g_s,grains_out,clog_last_exit_s,name\n"
                                  "bar,25,30,0,clog_exit,,12,0.4,a\n"
                                  "bar,25,30,1,clog_obstacle,,80,0.9,b\n"
                                  "bar,25,30,2,clog_exit,,700,3.7,c\n"
                                  "bar,25,30,3,no_clog,200,1900,,d\n"
                                  "bar,25,30,4,no_clog,200,1900,,e\n"
                                  "circle,25,30,0,no_clog,180,1900,,f\n",
                                  "runs.csv");
  const auto c = clogging_diagram(t, 1.0);
  ASSERT_EQ(c.size(), 2u);
  const auto& bar = c[1].shape == Shape::bar ? c[1] : c[0];
  EXPECT_EQ(bar.clogged.k, 3);
  EXPECT_EQ(bar.clogged.n, 5);
  const auto w = wilson_interval(3, 5);
  EXPECT_EQ(bar.clogged.lo, w.lo);
  ASSERT_TRUE(bar.early);
  EXPECT_EQ(bar.early->k, 2);  // 0.4 and 0.9 s
  EXPECT_EQ(bar.n_avalanche, 3);
  EXPECT_EQ(bar.n_censored, 2);
  EXPECT_NEAR(*bar.avalanche_mean, (12.0 + 80 + 700) / 3, 1e-12);
  // s = sample standard deviation of {12, 80, 700}; SE = s / sqrt(3).
  const double m = 264, s = std::sqrt(((12 - m) * (12 - m) + (80 - m) * (80 - m) + (700 - m) * (700 - m)) / 2);
  EXPECT_NEAR(*bar.avalanche_stderr, s / std::sqrt(3.0), 1e-9);
  const auto& circle = c[1].shape == Shape::bar ? c[0] : c[1];
  EXPECT_EQ(circle.clogged.k, 0);
  EXPECT_FALSE(circle.avalanche_mean);
  EXPECT_EQ(circle.early->k, 0);
}

TEST(ClogProbability, BadCellsNameLineAndValue) {
  try {
    parse_runs_table("shape,W_mm,L_mm,repeat,outcome,grains_out\nbar,25,30,0,clog_exit,-3\n", "runs.csv");
    FAIL();
  } catch (const ptv::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("grains_out"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_runs_table("shape,W_mm,L_mm,repeat,outcome,clog_last_exit_s\nbar,25,30,0,no_clog,2\n", "r.csv"),
               ptv::InputError);
}
