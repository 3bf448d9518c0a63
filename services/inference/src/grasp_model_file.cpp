#include "agdds/inference/grasp_model_file.hpp"

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace agdds::inference {
namespace {

constexpr const char* kMagic = "agdds-grasp-model";

nlohmann::json architecture_json(const GraspEnergyArchitecture& a) {
  return {{"query_point_count", a.query_point_count},     {"kernel_radius_m", a.kernel_radius_m},
          {"kernel_radius_count", a.kernel_radius_count}, {"kernel_cutoff_factor", a.kernel_cutoff_factor},
          {"noise_frequency_count", a.noise_frequency_count}, {"hidden_units", a.hidden_units},
          {"hidden_layers", 2},                          {"activation", "silu"},
          {"head", to_string(a.head)},                   {"pose_feature_scale_m", a.pose_feature_scale_m},
          {"gravity_features", a.gravity_features}};
}

GraspEnergyArchitecture architecture_from_json(const nlohmann::json& j) {
  GraspEnergyArchitecture a;
  a.query_point_count = j.at("query_point_count").get<int>();
  a.kernel_radius_m = j.at("kernel_radius_m").get<double>();
  a.kernel_radius_count = j.at("kernel_radius_count").get<int>();
  a.kernel_cutoff_factor = j.at("kernel_cutoff_factor").get<double>();
  a.noise_frequency_count = j.at("noise_frequency_count").get<int>();
  a.hidden_units = j.at("hidden_units").get<int>();
  if (j.at("hidden_layers").get<int>() != 2) throw std::runtime_error("hidden_layers must be 2");
  if (j.at("activation").get<std::string>() != "silu") throw std::runtime_error("activation must be silu");
  const std::string head = j.at("head").get<std::string>();
  if (head == "unnormalized") a.head = ProbabilityHead::kUnnormalized;
  else if (head == "normalized") a.head = ProbabilityHead::kNormalized;
  else throw std::runtime_error("unknown head '" + head + "'");
  a.pose_feature_scale_m = j.value("pose_feature_scale_m", 0.0);  // absent in files made before it: off
  a.gravity_features = j.value("gravity_features", false);         // the same
  return a;
}

bool little_endian() {
  const std::uint16_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

}  // namespace

void save_grasp_model(const std::string& path, const GraspEnergyModel& model, const std::string& training_set_hash,
                      const std::string& command_line) {
  if (!little_endian()) throw std::runtime_error("save_grasp_model: only little-endian hosts are supported");
  nlohmann::json header = {{"format_version", kGraspModelFormatVersion},
                           {"architecture", architecture_json(model.architecture())},
                           {"parameter_count", model.parameter_count()},
                           {"training_set_hash", training_set_hash},
                           {"command_line", command_line}};
  if (!model.calibration().identity())
    header["calibration"] = {{"scale", model.calibration().scale},
                             {"bias", model.calibration().bias},
                             {"fitted_on", model.calibration().fitted_on}};
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("save_grasp_model: cannot open " + path + " for writing");
  out << kMagic << '\n' << header.dump() << '\n';
  out.write(reinterpret_cast<const char*>(model.parameters().data()),
            static_cast<std::streamsize>(sizeof(double) * model.parameters().size()));
  if (!out) throw std::runtime_error("save_grasp_model: writing " + path + " failed");
}

GraspModelFile load_grasp_model(const std::string& path, const std::optional<GraspEnergyArchitecture>& expected) {
  auto fail = [&](const std::string& why) -> std::runtime_error {
    return std::runtime_error("grasp model file " + path + ": " + why);
  };
  if (!little_endian()) throw fail("only little-endian hosts are supported");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw fail("cannot open it");
  std::string magic, header_line;
  if (!std::getline(in, magic) || magic != kMagic) throw fail("not a grasp model file (first line is not '" + std::string(kMagic) + "')");
  if (!std::getline(in, header_line)) throw fail("no header line");
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(header_line);
  } catch (const std::exception& e) {
    throw fail(std::string("header is not JSON: ") + e.what());
  }
  GraspEnergyArchitecture arch;
  int parameter_count = 0;
  std::string hash, command;
  ProbabilityCalibration calibration;  // absent (files before it, or none fitted): identity
  try {
    const int version = header.at("format_version").get<int>();
    if (version != kGraspModelFormatVersion)
      throw fail("format version " + std::to_string(version) + ", this build reads version " +
                 std::to_string(kGraspModelFormatVersion));
    arch = architecture_from_json(header.at("architecture"));
    arch.validate();
    parameter_count = header.at("parameter_count").get<int>();
    hash = header.at("training_set_hash").get<std::string>();
    command = header.at("command_line").get<std::string>();
    if (header.contains("calibration")) {
      calibration.scale = header.at("calibration").at("scale").get<double>();
      calibration.bias = header.at("calibration").at("bias").get<double>();
      calibration.fitted_on = header.at("calibration").value("fitted_on", std::string());
      if (const std::string why = calibration.problem(); !why.empty()) throw fail(why);
    }
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).rfind("grasp model file", 0) == 0) throw;
    throw fail(std::string("bad header: ") + e.what());
  } catch (const std::exception& e) {
    throw fail(std::string("bad header: ") + e.what());
  }
  if (expected) {
    const std::string diff = arch.first_difference(*expected);
    if (!diff.empty()) throw fail("architecture does not match (file vs expected) " + diff);
  }
  if (parameter_count != arch.parameter_count())
    throw fail("parameter_count " + std::to_string(parameter_count) + " does not match its architecture (" +
               std::to_string(arch.parameter_count()) + ")");
  Eigen::VectorXd parameters(parameter_count);
  in.read(reinterpret_cast<char*>(parameters.data()), static_cast<std::streamsize>(sizeof(double) * parameter_count));
  if (in.gcount() != static_cast<std::streamsize>(sizeof(double) * parameter_count))
    throw fail("truncated: " + std::to_string(in.gcount() / static_cast<long>(sizeof(double))) + " of " +
               std::to_string(parameter_count) + " parameters");
  if (in.peek() != std::char_traits<char>::eof()) throw fail("extra bytes after the parameters");
  if (!parameters.allFinite()) throw fail("a parameter is not finite");
  GraspEnergyModel model(arch, std::move(parameters));
  model.set_calibration(calibration);
  return {std::move(model), hash, command};
}

}  // namespace agdds::inference
