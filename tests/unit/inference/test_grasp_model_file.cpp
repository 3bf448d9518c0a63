// The weights file round-trips bit for bit and refuses files that do not match, naming why.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "agdds/inference/grasp_model_file.hpp"

namespace agdds::inference {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("agdds_" + std::to_string(::getpid()) + "_" + name)).string();
}

std::string load_error(const std::string& path, const std::optional<GraspEnergyArchitecture>& expected = std::nullopt) {
  try {
    load_grasp_model(path, expected);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(GraspModelFile, RoundTripKeepsEveryParameterAndTheProvenance) {
  GraspEnergyArchitecture a;
  a.hidden_units = 32;
  a.head = ProbabilityHead::kNormalized;
  GraspEnergyModel m(a, 3);
  m.mutable_parameters()(m.log_temperature_index()) = -0.25;
  const std::string path = temp_path("roundtrip.bin");
  save_grasp_model(path, m, "sha256:abc", "agdds_train_grasp_model --seed 3");
  const GraspModelFile f = load_grasp_model(path, a);
  EXPECT_EQ(f.model.parameters(), m.parameters());
  EXPECT_EQ(f.model.architecture().first_difference(a), "");
  EXPECT_EQ(f.training_set_hash, "sha256:abc");
  EXPECT_EQ(f.command_line, "agdds_train_grasp_model --seed 3");
  std::filesystem::remove(path);
}

TEST(GraspModelFile, CalibrationRoundTripsAndAFileWithoutOneLoadsAsIdentity) {
  GraspEnergyArchitecture a;
  a.hidden_units = 8;
  GraspEnergyModel m(a, 5);
  const std::string plain = temp_path("plain.bin"), calibrated = temp_path("calibrated.bin");
  save_grasp_model(plain, m, "h", "c");
  EXPECT_TRUE(load_grasp_model(plain).model.calibration().identity());
  std::ifstream in(plain);
  std::string magic, header;
  std::getline(in, magic);
  std::getline(in, header);
  EXPECT_EQ(header.find("calibration"), std::string::npos) << "no field for an identity calibration: " << header;

  ProbabilityCalibration cal;
  cal.scale = 0.6;
  cal.bias = -1.25;
  cal.fitted_on = "test samples";
  m.set_calibration(cal);
  save_grasp_model(calibrated, m, "h", "c");
  const GraspModelFile f = load_grasp_model(calibrated);
  EXPECT_EQ(f.model.calibration().scale, 0.6);
  EXPECT_EQ(f.model.calibration().bias, -1.25);
  EXPECT_EQ(f.model.calibration().fitted_on, "test samples");
  EXPECT_EQ(f.model.parameters(), m.parameters());

  ProbabilityCalibration backwards;
  backwards.scale = -1.0;
  EXPECT_THROW(m.set_calibration(backwards), std::invalid_argument);
  std::filesystem::remove(plain);
  std::filesystem::remove(calibrated);
}

TEST(GraspModelFile, OtherArchitectureIsRefusedNamingTheSetting) {
  GraspEnergyArchitecture a;
  a.hidden_units = 32;
  const std::string path = temp_path("arch.bin");
  save_grasp_model(path, GraspEnergyModel(a, 1), "h", "c");
  GraspEnergyArchitecture expected;  // 128 hidden units
  const std::string e = load_error(path, expected);
  EXPECT_NE(e.find("hidden_units: 32 vs 128"), std::string::npos) << e;
  std::filesystem::remove(path);
}

TEST(GraspModelFile, GivenAFileFromBeforePoseFeaturesThenItLoadsWithoutThem) {
  GraspEnergyArchitecture a;
  a.hidden_units = 8;
  a.pose_feature_scale_m = 0.0;
  const std::string path = temp_path("old.bin");
  const GraspEnergyModel m(a, 2);
  save_grasp_model(path, m, "h", "c");
  std::ifstream in(path, std::ios::binary);
  std::string magic, header;
  std::getline(in, magic);
  std::getline(in, header);
  const std::string payload((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  const std::string field = ",\"pose_feature_scale_m\":0.0";
  const auto at = header.find(field);
  ASSERT_NE(at, std::string::npos) << header;
  header.erase(at, field.size());
  std::ofstream(path, std::ios::binary) << magic << '\n' << header << '\n' << payload;
  const GraspModelFile f = load_grasp_model(path);
  EXPECT_FALSE(f.model.architecture().has_pose_features());
  EXPECT_EQ(f.model.parameters(), m.parameters());
  GraspEnergyArchitecture with = a;
  with.pose_feature_scale_m = 0.1;
  EXPECT_NE(load_error(path, with).find("pose_feature_scale_m: 0 vs 0.1"), std::string::npos) << load_error(path, with);
  std::filesystem::remove(path);
}

TEST(GraspModelFile, GravityFeaturesAreStoredAndAFileWithoutTheFieldLoadsWithoutThem) {
  GraspEnergyArchitecture a;
  a.hidden_units = 8;
  a.gravity_features = true;
  const std::string path = temp_path("gravity.bin");
  const GraspEnergyModel m(a, 3);
  EXPECT_EQ(m.architecture().input_size(), GraspEnergyArchitecture{}.input_size() + 2);
  save_grasp_model(path, m, "h", "c");
  EXPECT_TRUE(load_grasp_model(path).model.architecture().gravity_features);
  GraspEnergyArchitecture without = a;
  without.gravity_features = false;
  EXPECT_NE(load_error(path, without).find("gravity_features: 1 vs 0"), std::string::npos) << load_error(path, without);
  std::filesystem::remove(path);
  // The shipped file predates the field.
  EXPECT_FALSE(GraspEnergyArchitecture{}.gravity_features);
}

TEST(GraspModelFile, TruncatedOtherVersionAndForeignFilesAreRefused) {
  GraspEnergyArchitecture a;
  a.hidden_units = 8;
  const std::string path = temp_path("bad.bin");
  save_grasp_model(path, GraspEnergyModel(a, 1), "h", "c");
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 8);
  EXPECT_NE(load_error(path).find("truncated"), std::string::npos) << load_error(path);

  std::ifstream in(path, std::ios::binary);
  std::string magic, header;
  std::getline(in, magic);
  std::getline(in, header);
  in.close();
  const auto at = header.find("\"format_version\":1");
  ASSERT_NE(at, std::string::npos) << header;
  header.replace(at, 18, "\"format_version\":9");
  std::ofstream(path, std::ios::binary) << magic << '\n' << header << '\n';
  EXPECT_NE(load_error(path).find("format version 9"), std::string::npos) << load_error(path);

  std::ofstream(path, std::ios::binary) << "P6\n1 1\n255\n";
  EXPECT_NE(load_error(path).find("not a grasp model file"), std::string::npos);
  std::filesystem::remove(path);
  EXPECT_NE(load_error(path).find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace agdds::inference
