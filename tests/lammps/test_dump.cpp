// LAMMPS dump reader: conversion to the physical frame checked against values
// computed by hand (constants below written out, not taken from the reader),
// and strict errors naming file, line and value.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "ptv/core/error.hpp"
#include "ptv/lammps/dump.hpp"

namespace fs = std::filesystem;
using ptv::lammps::DumpOptions;
using ptv::lammps::read_dump;

namespace {

// sqrt(6.35e-3 m / 9.80665 m s^-2) and sqrt(9.80665 * 6.35e-3) m/s in mm/s,
// evaluated independently (python: math.sqrt(6.35e-3/9.80665)).
constexpr double kTimeUnit = 0.025446410262372657;  // s
constexpr double kVelUnit = 249.5440391994968;      // mm/s

fs::path write(const std::string& name, const std::string& text) {
  fs::create_directories(PTV_TEST_TMP);
  const fs::path p = fs::path(PTV_TEST_TMP) / name;
  std::ofstream(p) << text;
  return p;
}

std::string block(long step, const std::string& rows, int n, const std::string& cols = "id x y vx vy radius") {
  return "ITEM: TIMESTEP\n" + std::to_string(step) + "\nITEM: NUMBER OF ATOMS\n" + std::to_string(n) +
         "\nITEM: BOX BOUNDS ff ff pp\n-17 17\n-4 76\n-0.5 0.5\nITEM: ATOMS " + cols + "\n" + rows;
}

DumpOptions opts() {
  DumpOptions o;
  o.dt = 4e-4;
  return o;
}

std::string error_of(const fs::path& p, const DumpOptions& o = opts()) {
  try {
    read_dump(p, o);
  } catch (const ptv::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(LammpsDump, ConvertsToPhysicalFrame) {
  // Two frames 197 steps apart (silo.in at dt = 4e-4), rows deliberately out of id order.
  const auto p = write("two.lammpstrj",
                       block(0, "7 1.0 2.0 0.5 -1.5 0.5\n3 -2.5 0.25 0 0.25 0.5\n", 2) +
                           block(197, "3 -2.5 0.125 0 0 0.5\n", 1));
  const auto t = read_dump(p, opts());
  ASSERT_EQ(t.points.size(), 3u);
  ASSERT_EQ(t.vx_instantaneous_mm_s.size(), 3u);
  // Frame 0 sorted by id: id 3 first.
  EXPECT_EQ(t.points[0].id, 3);
  EXPECT_EQ(t.points[0].frame, 0);
  EXPECT_DOUBLE_EQ(t.points[0].time_s, 0.0);
  EXPECT_NEAR(t.points[0].x_mm, -15.875, 1e-12);   // -2.5 * 6.35
  EXPECT_NEAR(t.points[0].y_mm, -1.5875, 1e-12);   // -(0.25 * 6.35): above the floor -> y < 0
  EXPECT_NEAR(t.points[0].r_mm, 3.175, 1e-12);
  EXPECT_NEAR(t.vy_instantaneous_mm_s[0], -62.3860097998742, 1e-9);  // vy up 0.25 -> -0.25 sqrt(gd)
  EXPECT_EQ(t.points[1].id, 7);
  EXPECT_NEAR(t.points[1].x_mm, 6.35, 1e-12);
  EXPECT_NEAR(t.points[1].y_mm, -12.7, 1e-12);
  EXPECT_NEAR(t.vx_instantaneous_mm_s[1], 0.5 * kVelUnit, 1e-9);
  EXPECT_NEAR(t.vy_instantaneous_mm_s[1], 1.5 * kVelUnit, 1e-9);  // falling (vy < 0 up) -> positive down
  EXPECT_NEAR(t.vy_instantaneous_mm_s[1], 374.3160587992452, 1e-9);
  // Frame 1 at step 197: 197 * 4e-4 * sqrt(d/g) = 2.00518 ms.
  EXPECT_EQ(t.points[2].frame, 1);
  EXPECT_NEAR(t.points[2].time_s, 0.0020051771286749656, 1e-15);
  EXPECT_NEAR(t.points[2].y_mm, -0.79375, 1e-12);
  EXPECT_NEAR(t.frame_interval_s, 197 * 4e-4 * kTimeUnit, 1e-15);
  EXPECT_EQ(t.info.source_kind, "lammps");
  EXPECT_NEAR(t.info.extra["t_unit_s"].get<double>(), kTimeUnit, 1e-15);
}

TEST(LammpsDump, OtherDiameterAndNoVelocityColumns) {
  const auto p = write("novel.lammpstrj", block(10, "1 0 1 0.5\n", 1, "id x y radius") +
                                              block(20, "1 0 0.5 0.5\n", 1, "id x y radius"));
  DumpOptions o = opts();
  o.d_mm = 2.0;
  o.dt = 1e-3;
  const auto t = read_dump(p, o);
  EXPECT_TRUE(t.vx_instantaneous_mm_s.empty());
  EXPECT_NEAR(t.points[0].y_mm, -2.0, 1e-12);
  EXPECT_NEAR(t.points[0].r_mm, 1.0, 1e-12);
  // time unit sqrt(2e-3 / 9.80665) = 0.014280869... s (hand: 2e-3/9.80665 = 2.0394324e-4).
  EXPECT_NEAR(t.points[0].time_s, 10 * 1e-3 * std::sqrt(2.0394324259558e-4), 1e-12);
}

TEST(LammpsDump, ColumnOrderFollowsHeader) {
  const auto p = write("order.lammpstrj", block(0, "0.5 -1 3 9\n", 1, "radius y x id") +
                                              block(5, "0.5 -1 3 9\n", 1, "radius y x id"));
  const auto t = read_dump(p, opts());
  EXPECT_EQ(t.points[0].id, 9);
  EXPECT_NEAR(t.points[0].x_mm, 19.05, 1e-12);
  EXPECT_NEAR(t.points[0].y_mm, 6.35, 1e-12);  // below the floor surface: y_mm > 0
}

TEST(LammpsDump, TruncatedBlockNamesFileAndLine) {
  const auto p = write("trunc.lammpstrj", block(0, "1 0 1 0 0 0.5\n2 1 1 0 0 0.5\n", 3));
  const auto e = error_of(p);
  EXPECT_NE(e.find("trunc.lammpstrj:11"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  EXPECT_NE(e.find("2 of 3"), std::string::npos) << e;
}

TEST(LammpsDump, WrongAtomCount) {
  // Announces 3 atoms, has 2, then the next block starts.
  const auto p = write("count.lammpstrj", block(0, "1 0 1 0 0 0.5\n2 1 1 0 0 0.5\n", 3) +
                                              block(197, "1 0 1 0 0 0.5\n", 1));
  const auto e = error_of(p);
  EXPECT_NE(e.find("count.lammpstrj:12"), std::string::npos) << e;
  EXPECT_NE(e.find("wrong atom count"), std::string::npos) << e;
  // Announces 1 atom, has 2: the extra row is not the next block's header.
  const auto p2 = write("count2.lammpstrj", block(0, "1 0 1 0 0 0.5\n2 1 1 0 0 0.5\n", 1));
  const auto e2 = error_of(p2);
  EXPECT_NE(e2.find("count2.lammpstrj:11"), std::string::npos) << e2;
  EXPECT_NE(e2.find("ITEM: TIMESTEP"), std::string::npos) << e2;
}

TEST(LammpsDump, MissingColumns) {
  const auto p = write("nocol.lammpstrj", block(0, "1 0 1\n", 1, "id x y"));
  const auto e = error_of(p);
  EXPECT_NE(e.find("nocol.lammpstrj:9"), std::string::npos) << e;
  EXPECT_NE(e.find("'radius'"), std::string::npos) << e;
  const auto p2 = write("shortrow.lammpstrj", block(0, "1 0 1 0 0.5\n", 1));
  const auto e2 = error_of(p2);
  EXPECT_NE(e2.find("shortrow.lammpstrj:10"), std::string::npos) << e2;
  EXPECT_NE(e2.find("5 columns"), std::string::npos) << e2;
}

TEST(LammpsDump, NanIsRefused) {
  const auto p = write("nan.lammpstrj", block(0, "1 0 nan 0 0 0.5\n", 1) + block(1, "1 0 1 0 0 0.5\n", 1));
  const auto e = error_of(p);
  EXPECT_NE(e.find("nan.lammpstrj:10"), std::string::npos) << e;
  EXPECT_NE(e.find("'nan'"), std::string::npos) << e;
  const auto p2 = write("garbage.lammpstrj", block(0, "1 0 1 0 0x 0.5\n", 1));
  EXPECT_NE(error_of(p2).find("'0x'"), std::string::npos);
}

TEST(LammpsDump, StepsMustIncreaseAndIntervalMustBeKnown) {
  const auto p = write("steps.lammpstrj", block(5, "1 0 1 0 0 0.5\n", 1) + block(5, "1 0 1 0 0 0.5\n", 1));
  EXPECT_NE(error_of(p).find("does not increase"), std::string::npos);
  const auto one = write("one.lammpstrj", block(5, "1 0 1 0 0 0.5\n", 1));
  EXPECT_NE(error_of(one).find("one frame only"), std::string::npos);
  DumpOptions o = opts();
  o.frame_interval_s = 0.002;
  EXPECT_EQ(read_dump(one, o).points.size(), 1u);
  EXPECT_NE(error_of(write("empty.lammpstrj", "")).find("empty"), std::string::npos);
  const auto dup = write("dup.lammpstrj", block(0, "1 0 1 0 0 0.5\n1 0 2 0 0 0.5\n", 2));
  EXPECT_NE(error_of(dup).find("twice"), std::string::npos);
}

TEST(LammpsDump, BadOptionsAndMissingFile) {
  DumpOptions o;  // dt = 0
  const auto p = write("ok.lammpstrj", block(0, "1 0 1 0 0 0.5\n", 1));
  EXPECT_THROW(read_dump(p, o), ptv::ConfigError);
  EXPECT_THROW(read_dump(fs::path(PTV_TEST_TMP) / "absent.lammpstrj", opts()), ptv::InputError);
}
