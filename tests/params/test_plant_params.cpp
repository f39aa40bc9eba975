// hdrive_params: shipped files equal the built-in defaults; every error names file, key, problem.
#include "hdrive/params/plant_params.h"

#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>

namespace hdrive {
namespace {

std::string params_file(const std::string& name) { return std::string(HDRIVE_SOURCE_DIR) + "/sim/params/" + name; }

// Bit-identical: a run with the built-in set and one with the file must give the same log.
void expect_equal(const Rigid3Params& a, const Rigid3Params& b) {
  EXPECT_EQ(a.k_m, b.k_m);
  EXPECT_EQ(a.m_x, b.m_x);
  EXPECT_EQ(a.m_y, b.m_y);
  EXPECT_EQ(a.m_3, b.m_3);
  EXPECT_EQ(a.I, b.I);
  EXPECT_EQ(a.l, b.l);
  EXPECT_EQ(a.friction.c_s, b.friction.c_s);
  EXPECT_EQ(a.friction.c_v, b.friction.c_v);
  EXPECT_EQ(a.friction.varphi, b.friction.varphi);
}

void expect_equal(const Tilt4Params& a, const Tilt4Params& b) {
  EXPECT_EQ(a.D, b.D);
  EXPECT_EQ(a.L, b.L);
  EXPECT_EQ(a.m_Y1, b.m_Y1);
  EXPECT_EQ(a.m_Y2, b.m_Y2);
  EXPECT_EQ(a.m_X, b.m_X);
  EXPECT_EQ(a.m_p, b.m_p);
  EXPECT_EQ(a.m_b, b.m_b);
  EXPECT_EQ(a.I_p, b.I_p);
  EXPECT_EQ(a.I_b, b.I_b);
  EXPECT_EQ(a.k_m, b.k_m);
  EXPECT_EQ(a.friction.c_s, b.friction.c_s);
  EXPECT_EQ(a.friction.c_v, b.friction.c_v);
  EXPECT_EQ(a.friction.varphi, b.friction.varphi);
}

TEST(PlantParams, Table41FileEqualsRigid3Defaults) {
  const Rigid3Params p = load_rigid3_params(params_file("rigid3-table-4-1.yaml"));
  expect_equal(p, Rigid3Params{});
  // Independently: Table 4.1's multiples.
  EXPECT_NEAR(p.m_x, 0.21914 * 74.4, 1e-12);
  EXPECT_NEAR(p.friction.c_s, 0.3320 * 8e-4, 1e-15);
}

TEST(PlantParams, AppendixBFileEqualsTilt4Defaults) {
  const Tilt4Params p = load_tilt4_params(params_file("tilt4-appendix-b.yaml"));
  expect_equal(p, Tilt4Params{});
  EXPECT_NEAR(p.I_b, p.m_b * p.D * p.D / 3.0, 1e-12);
  EXPECT_EQ(p.friction.c_s, 0.0);
}

TEST(PlantParams, RigFileIsAppendixBPlusTable41Friction) {
  const Tilt4Params p = load_tilt4_params(params_file("tilt4-rig.yaml"));
  Tilt4Params expected;
  expected.friction = Rigid3Params{}.friction;
  expect_equal(p, expected);
}

TEST(PlantParams, ToYamlRoundTrips) {
  Rigid3Params r;
  r.m_x = 1.0 / 3.0;
  r.friction.varphi = 12.345678901234567;
  expect_equal(parse_plant_params(to_yaml(r), "log").rigid3, r);
  Tilt4Params t;
  t.m_Y2 = 2.0 / 7.0;
  t.friction.c_v = 1e-5;
  const PlantParams back = parse_plant_params(to_yaml(t), "log");
  EXPECT_EQ(back.model, ModelKind::tilt4);
  expect_equal(back.tilt4, t);
}

// The beam joints (tilt4.h) are optional tilt4 keys: absent = 0 (Appendix B, and to_yaml then
// writes nothing new), set = read and written back.
TEST(PlantParams, BeamJointsAreOptionalTilt4Keys) {
  const Tilt4Params plain = load_tilt4_params(params_file("tilt4-appendix-b.yaml"));
  EXPECT_EQ(plain.joint_stiffness, 0.0);
  EXPECT_EQ(plain.joint_damping, 0.0);
  EXPECT_EQ(to_yaml(plain).find("joint_"), std::string::npos);
  Tilt4Params t = plain;
  t.joint_stiffness = 4.112e4;
  t.joint_damping = 1.0 / 3.0;
  const Tilt4Params back = parse_plant_params(to_yaml(t), "log").tilt4;
  EXPECT_EQ(back.joint_stiffness, t.joint_stiffness);
  EXPECT_EQ(back.joint_damping, t.joint_damping);
}

class PlantParamsErrors : public ::testing::Test {
 protected:
  /// Copy a shipped file with the line starting with `from` replaced by `to` (appended when
  /// `from` is empty) and load it, returning the ParamsError message.
  std::string error_for(const std::string& file, const std::string& from, const std::string& to) {
    std::ifstream in(params_file(file));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (from.empty()) {
      text += to + "\n";
    } else {
      const auto at = text.find("\n" + from);  // `from` starts a line
      EXPECT_NE(at, std::string::npos) << from;
      const auto pos = at + 1;
      text.replace(pos, text.find('\n', pos) - pos, to);
    }
    // One file per process: CTest runs each test case as its own process, in parallel.
    path_ = ::testing::TempDir() + "/hdrive_params_case_" + std::to_string(::getpid()) + ".yaml";
    std::ofstream(path_) << text;
    try {
      (void)load_plant_params(path_);
    } catch (const ParamsError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no ParamsError for " << to;
    return {};
  }
  void expect_message(const std::string& msg, const std::string& key, const std::string& what) {
    EXPECT_NE(msg.find(path_), std::string::npos) << msg;
    EXPECT_NE(msg.find(key), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
  std::string path_;
};

TEST_F(PlantParamsErrors, MissingFile) {
  try {
    (void)load_plant_params("/nonexistent/plant.yaml");
    FAIL();
  } catch (const ParamsError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/plant.yaml: cannot open parameter file");
  }
}

TEST_F(PlantParamsErrors, UnknownKey) {
  expect_message(error_for("rigid3-table-4-1.yaml", "", "m_z: 3.0"), "'m_z'", "unknown key");
  // A tilt4 key in a rigid3 file is unknown too.
  expect_message(error_for("rigid3-table-4-1.yaml", "", "m_b: 3.0"), "'m_b'", "unknown key");
}

TEST_F(PlantParamsErrors, BeamJointsBelongToTilt4AndAreNonNegative) {
  expect_message(error_for("rigid3-table-4-1.yaml", "", "joint_stiffness: 1.0"), "'joint_stiffness'", "unknown key");
  expect_message(error_for("tilt4-appendix-b.yaml", "", "joint_damping: -1.0"), "'joint_damping'", "must be >= 0");
  expect_message(error_for("tilt4-appendix-b.yaml", "", "joint_stiffness: stiff"), "'joint_stiffness'", "expected a number");
}

TEST_F(PlantParamsErrors, WrongType) {
  expect_message(error_for("rigid3-table-4-1.yaml", "m_y:", "m_y: heavy"), "'m_y'", "expected a number, got 'heavy'");
  expect_message(error_for("tilt4-rig.yaml", "D:", "D: [0.3, 0.3]"), "'D'", "expected a number, got a list");
}

TEST_F(PlantParamsErrors, MissingKey) {
  expect_message(error_for("rigid3-table-4-1.yaml", "varphi:", "# varphi removed"), "'varphi'", "missing key");
  expect_message(error_for("tilt4-appendix-b.yaml", "I_b:", ""), "'I_b'", "missing key");
  expect_message(error_for("rigid3-table-4-1.yaml", "model:", ""), "'model'", "missing key");
}

TEST_F(PlantParamsErrors, BadModel) {
  expect_message(error_for("rigid3-table-4-1.yaml", "model:", "model: rigid4"), "'model'", "must be rigid3 or tilt4");
}

TEST_F(PlantParamsErrors, NotFinite) {
  expect_message(error_for("rigid3-table-4-1.yaml", "l:", "l: .nan"), "'l'", "must be finite");
  expect_message(error_for("tilt4-rig.yaml", "c_v:", "c_v: .inf"), "'c_v'", "must be finite");
}

TEST_F(PlantParamsErrors, NonPositiveMassOrInertia) {
  expect_message(error_for("rigid3-table-4-1.yaml", "m_x:", "m_x: -16.3"), "'m_x'", "must be > 0, got -16.3");
  expect_message(error_for("rigid3-table-4-1.yaml", "I:", "I: 0"), "'I'", "must be > 0, got 0");
  expect_message(error_for("tilt4-appendix-b.yaml", "m_b:", "m_b: 0.0"), "'m_b'", "must be > 0");
  expect_message(error_for("tilt4-appendix-b.yaml", "I_p:", "I_p: -1e-4"), "'I_p'", "must be > 0");
  expect_message(error_for("tilt4-rig.yaml", "c_s:", "c_s: -0.1"), "'c_s'", "must be >= 0");
}

TEST_F(PlantParamsErrors, SingularRigid3MassMatrix) {
  // det M(theta) = m_x m_y I - (m_3 l)^2 (m_x cos^2 + m_y sin^2/2) < 0 at theta = 0 when
  // I < (m_3 l)^2 / m_y = 3.4e-6.
  expect_message(error_for("rigid3-table-4-1.yaml", "I:", "I: 3.0e-6"), "mass matrix", "singular at theta = 0 rad");
  // Just above the bound (with margin) loads.
  Rigid3Params ok;
  ok.I = 4e-6;
  EXPECT_NO_THROW(validate(ok, "code"));
}

TEST_F(PlantParamsErrors, IllConditionedTilt4MassMatrix) {
  // With positive masses M is positive definite; a carriage 1e15 times lighter than the rest
  // makes it numerically singular at the rest point.
  const std::string msg = error_for("tilt4-appendix-b.yaml", "m_X:", "m_X: 1e-14\nm_p_unused: 0");
  EXPECT_NE(msg.find("unknown key 'm_p_unused'"), std::string::npos) << msg;
  Tilt4Params p;
  p.m_X = 1e-14;
  p.m_p = 1e-14;
  try {
    validate(p, "code");
    FAIL();
  } catch (const ParamsError& e) {
    EXPECT_NE(std::string(e.what()).find("code: tilt4 mass matrix"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rest point"), std::string::npos) << e.what();
  }
}

TEST_F(PlantParamsErrors, WrongModelForTypedLoader) {
  try {
    (void)load_tilt4_params(params_file("rigid3-table-4-1.yaml"));
    FAIL();
  } catch (const ParamsError& e) {
    EXPECT_NE(std::string(e.what()).find("expected tilt4, got rigid3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hdrive

namespace hdrive {
namespace {

TEST(TwinParams, RigYamlSwitchesEveryEffectOn) {
  const PlantParams p = load_plant_params(params_file("rig.yaml"));
  ASSERT_EQ(p.model, ModelKind::tilt4);
  const twin::TwinEffects& e = p.effects;
  EXPECT_TRUE(e.any_axis_friction());
  EXPECT_TRUE(e.bearing.active());
  EXPECT_TRUE(e.cogging.active());
  EXPECT_TRUE(e.gravity.active());
  EXPECT_TRUE(e.modes[0].active() && e.modes[1].active());
  EXPECT_EQ(e.modes[0].frequency, 85.0);
  EXPECT_EQ(e.modes[1].frequency, 155.0);
  EXPECT_GT(e.sensors.resolution[3], 0.0);
  EXPECT_EQ(e.sensors.seed, 17u);
  EXPECT_EQ(e.amplifier.delay_samples, 1);
  EXPECT_EQ(e.substeps, 8);
}

TEST(TwinParams, TheNominalFilesHaveNoEffectAndWriteNoEffectKey) {
  for (const char* f : {"tilt4-rig.yaml", "tilt4-appendix-b.yaml", "rigid3-table-4-1.yaml"}) {
    const PlantParams p = load_plant_params(params_file(f));
    EXPECT_FALSE(p.effects.any()) << f;
    EXPECT_EQ(effects_yaml(p.effects), "") << f;
  }
}

TEST(TwinParams, EffectsRoundTripThroughYaml) {
  const PlantParams p = load_plant_params(params_file("rig.yaml"));
  const PlantParams back = parse_plant_params(to_yaml(p.tilt4) + effects_yaml(p.effects), "log");
  EXPECT_EQ(effects_yaml(back.effects), effects_yaml(p.effects));
  EXPECT_EQ(back.effects.bearing.stiction, p.effects.bearing.stiction);
  EXPECT_EQ(back.effects.sensors.resolution[3], p.effects.sensors.resolution[3]);
}

TEST(TwinParams, BadEffectKeysAreErrors) {
  const std::string base = to_yaml(Tilt4Params{});
  const auto error = [&](const std::string& extra) {
    try {
      (void)parse_plant_params(base + extra, "t.yaml");
    } catch (const ParamsError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("friction_x_colomb: 1.0\n").find("unknown key 'friction_x_colomb'"), std::string::npos);
  EXPECT_NE(error("friction_x_coulomb: -1.0\n").find("must be >= 0"), std::string::npos);
  EXPECT_NE(error("delay_samples: 9\n").find("must be in 0..4"), std::string::npos);
  EXPECT_NE(error("delay_samples: 0.5\n").find("expected an integer"), std::string::npos);
  EXPECT_NE(error("friction_y1_coulomb: 5.0\nfriction_y1_stiction: 4.0\n").find("stiction must be >="), std::string::npos);
  EXPECT_NE(error("cogging_amplitude: 4.0\n").find("pitch"), std::string::npos);
  EXPECT_EQ(error("gravity_angle: -0.5\ngravity_torque: 1e-3\n"), "");
}

}  // namespace
}  // namespace hdrive
