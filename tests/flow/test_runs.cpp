// Runs table validation and the clogging-diagram aggregation rule.
#include <gtest/gtest.h>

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
