#include "grasp_training.hpp"

#include <algorithm>
#include <chrono>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "agdds/grasp/se3_noise.hpp"
#include "agdds/splat/thread_pool.hpp"
#include "average_precision.hpp"

namespace agdds::grasp_training {

using inference::GraspEnergyModel;
using inference::GraspEnergyWorkspace;
using inference::ScenePointIndex;

void TrainingSettings::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("training settings: " + what); };
  if (epochs < 1) fail("epochs < 1");
  if (batch_size < 2) fail("batch_size < 2");
  if (!(learning_rate > 0.0) || !std::isfinite(learning_rate)) fail("learning_rate must be > 0");
  if (!(learning_rate_decay > 0.0)) fail("learning_rate_decay must be > 0");
  if (decay_every_epochs < 0) fail("decay_every_epochs < 0");
  if (!(adam_beta1 >= 0.0 && adam_beta1 < 1.0) || !(adam_beta2 >= 0.0 && adam_beta2 < 1.0)) fail("Adam betas must be in [0, 1)");
  if (!(adam_epsilon > 0.0)) fail("adam_epsilon must be > 0");
  if (!(score_matching_weight >= 0.0) || !(average_precision_weight >= 0.0)) fail("loss weights must be >= 0");
  if (average_precision_bins < 2) fail("average_precision_bins < 2");
  if (!(score_k_min > 0.0 && score_k_min <= score_k_max)) fail("need 0 < score_k_min <= score_k_max");
  if (!(ap_k_min > 0.0 && ap_k_min <= ap_k_max)) fail("need 0 < ap_k_min <= ap_k_max");
  if (!(validation_k > 0.0)) fail("validation_k must be > 0");
  if (!(finite_difference_step > 0.0)) fail("finite_difference_step must be > 0");
  if (chunk_size < 1) fail("chunk_size < 1");
  if (max_validation_items < 0) fail("max_validation_items < 0");
}

std::string TrainingSettings::fingerprint() const {
  char text[512];
  std::snprintf(text, sizeof text,
                "seed %llu batch %d lr %.17g decay %.17g every %d adam %.17g %.17g %.17g weights %.17g %.17g bins %d "
                "k_sm %.17g %.17g k_ap %.17g %.17g k_val %.17g eps %.17g chunk %d",
                static_cast<unsigned long long>(seed), batch_size, learning_rate, learning_rate_decay, decay_every_epochs,
                adam_beta1, adam_beta2, adam_epsilon, score_matching_weight, average_precision_weight,
                average_precision_bins, score_k_min, score_k_max, ap_k_min, ap_k_max, validation_k,
                finite_difference_step, chunk_size);
  return text;
}

double noise_sigma(double k) { return std::sqrt((std::pow(0.5, 2.0 * k) - 1.0) / (2.0 * std::log(0.5))); }

namespace {

// U[0, 1) from the raw 53 high bits (the same numbers with every standard library).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// The grasp relative to the map's centre, turned by yaw copy `yaw` (0: as recorded).
Pose centre_pose(const TrainingData& data, const TrainingItem& item, int yaw = 0) {
  const TrainingScene& scene = data.scenes[item.scene];
  Pose g = scene.world_T_tcp[item.grasp];
  g.translation() -= scene.maps[item.map].points.centre_world;
  if (yaw == 0) return g;
  const int count = static_cast<int>(scene.maps[item.map].yaw_indices.size());
  const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw_rad(yaw, count), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Pose turned = Pose::Identity();
  turned.linear() = r * g.linear();
  turned.translation() = r * g.translation();
  return turned;
}

const ScenePointIndex& item_index(const TrainingData& data, const TrainingItem& item, int yaw = 0) {
  const TrainingMap& map = data.scenes[item.scene].maps[item.map];
  return yaw == 0 ? *map.index : *map.yaw_indices[yaw];
}

int yaw_copy_count(const TrainingData& data, const TrainingItem& item) {
  return std::max<int>(1, static_cast<int>(data.scenes[item.scene].maps[item.map].yaw_indices.size()));
}

bool item_success(const TrainingData& data, const TrainingItem& item) {
  return data.scenes[item.scene].success[item.grasp] != 0;
}

// Energy (E_S or E_F) at g, its partials with respect to (a_S, a_F).
struct EnergyAt {
  double energy;
  double d_a[2];
};

EnergyAt energy_at(const GraspEnergyModel& model, const ScenePointIndex& index, const Pose& g, double sigma, bool success,
                   GraspEnergyWorkspace& workspace) {
  const inference::GraspLogits a = model.forward(index, g, sigma, workspace);
  const inference::GraspHeadOutput h =
      inference::evaluate_head(a.a_success, a.a_failure, model.log_temperature(), model.architecture().head);
  if (success) return {h.energy_success, {h.d_energy_success_d_a[0], h.d_energy_success_d_a[1]}};
  return {h.energy_failure, {h.d_energy_failure_d_a[0], h.d_energy_failure_d_a[1]}};
}

// Residual r = grad E(g~) - z / sigma in the scaled tangent, exact.
Vector6d score_residual(const GraspEnergyModel& model, const ScenePointIndex& index, const Pose& noisy, bool success,
                        const ScoreMatchingNoise& noise, GraspEnergyWorkspace& workspace) {
  const EnergyAt e = energy_at(model, index, noisy, noise.sigma, success, workspace);
  Vector6d gradient_m = Vector6d::Zero();
  inference::LogitGradientSinks sinks;
  sinks.pose = &gradient_m;
  model.backward(index, noisy, e.d_a[0], e.d_a[1], workspace, sinks);
  return grasp::to_scaled_tangent(gradient_m) - noise.z / noise.sigma;
}

}  // namespace

ScoreMatchingNoise draw_score_matching_noise(double k_min, double k_max, std::mt19937_64& rng) {
  ScoreMatchingNoise n;
  const double k = k_min + (k_max - k_min) * uniform01(rng);
  n.sigma = noise_sigma(k);
  n.z = grasp::standard_normal6(rng);
  return n;
}

double score_matching_loss(const GraspEnergyModel& model, const ScenePointIndex& index, const Pose& centre_T_tcp,
                           bool success, const ScoreMatchingNoise& noise, GraspEnergyWorkspace& workspace) {
  const Pose noisy = grasp::apply_grasp_step(centre_T_tcp, noise.sigma * noise.z);
  return score_residual(model, index, noisy, success, noise, workspace).cwiseAbs().mean();
}

double score_matching_loss_and_gradient(const GraspEnergyModel& model, const ScenePointIndex& index,
                                        const Pose& centre_T_tcp, bool success, const ScoreMatchingNoise& noise,
                                        double finite_difference_step, double weight, GraspEnergyWorkspace& workspace,
                                        Eigen::VectorXd* parameter_gradient) {
  const Pose noisy = grasp::apply_grasp_step(centre_T_tcp, noise.sigma * noise.z);
  const Vector6d residual = score_residual(model, index, noisy, success, noise, workspace);
  const double loss = residual.cwiseAbs().mean();
  if (weight == 0.0) return loss;
  Vector6d direction;
  for (int j = 0; j < 6; ++j) direction(j) = residual(j) > 0.0 ? 1.0 : residual(j) < 0.0 ? -1.0 : 0.0;
  if (direction.isZero()) return loss;
  // d loss / d theta = (1/6) d/d eps [dE/dtheta(step(g~, eps s))] at 0, by central differences.
  const double c = weight / (6.0 * 2.0 * finite_difference_step);
  inference::LogitGradientSinks sinks;
  sinks.parameters = parameter_gradient;
  const int t_index = model.log_temperature_index();
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? 1.0 : -1.0;
    const Pose g = grasp::apply_grasp_step(noisy, sign * finite_difference_step * direction);
    const EnergyAt e = energy_at(model, index, g, noise.sigma, success, workspace);
    model.backward(index, g, sign * c * e.d_a[0], sign * c * e.d_a[1], workspace, sinks);
    (*parameter_gradient)(t_index) += sign * c * e.energy;  // dE/dT = E
  }
  return loss;
}

BatchLoss batch_loss_and_gradient(const GraspEnergyModel& model, const TrainingData& data,
                                  const std::vector<TrainingItem>& batch, const TrainingSettings& settings,
                                  std::uint64_t step_seed, splat::ThreadPool& pool, TrainingScratch& scratch,
                                  Eigen::VectorXd* gradient) {
  const int n = static_cast<int>(batch.size());
  const int p = model.parameter_count();
  while (static_cast<int>(scratch.workspaces.size()) < pool.thread_count())
    scratch.workspaces.emplace_back(model.architecture());
  const int chunk_count = (n + settings.chunk_size - 1) / settings.chunk_size;
  scratch.chunk_gradients.resize(std::max<std::size_t>(scratch.chunk_gradients.size(), chunk_count));

  // Pass 1: p_S, p_F of each clean grasp at a low noise level, and their partials.
  std::vector<double> ap_sigma(n), p_success(n), p_failure(n), dps_da(2 * n), dpf_da(2 * n);
  std::vector<std::uint8_t> success(n), failure(n);
  std::vector<int> yaw(n);
  pool.parallel_for(n, [&](int i, int thread) {
    std::mt19937_64 rng(grasp::sample_stream_seed(step_seed, static_cast<std::uint64_t>(i)));
    ap_sigma[i] = noise_sigma(settings.ap_k_min + (settings.ap_k_max - settings.ap_k_min) * uniform01(rng));
    yaw[i] = static_cast<int>(rng() % static_cast<std::uint64_t>(yaw_copy_count(data, batch[i])));
    const inference::GraspLogits a = model.forward(item_index(data, batch[i], yaw[i]), centre_pose(data, batch[i], yaw[i]),
                                                   ap_sigma[i], scratch.workspaces[thread]);
    const inference::GraspHeadOutput h =
        inference::evaluate_head(a.a_success, a.a_failure, model.log_temperature(), model.architecture().head);
    p_success[i] = h.p_success;
    p_failure[i] = h.p_failure;
    dps_da[2 * i] = h.d_p_success_d_a[0];
    dps_da[2 * i + 1] = h.d_p_success_d_a[1];
    dpf_da[2 * i] = h.p_failure * h.d_log_p_failure_d_a[0];
    dpf_da[2 * i + 1] = h.p_failure * h.d_log_p_failure_d_a[1];
    success[i] = item_success(data, batch[i]) ? 1 : 0;
    failure[i] = 1 - success[i];
  });
  std::vector<double> d_ap_success, d_ap_failure;
  const double ap_success = quantized_average_precision(p_success, success, settings.average_precision_bins, &d_ap_success);
  const double ap_failure = quantized_average_precision(p_failure, failure, settings.average_precision_bins, &d_ap_failure);
  BatchLoss loss;
  loss.average_precision = 0.5 * (1.0 - ap_success) + 0.5 * (1.0 - ap_failure);

  // Pass 2, in fixed chunks: the AP loss's backward and score matching.
  std::vector<double> item_score_loss(n, 0.0);
  const double w_ap = settings.average_precision_weight;
  const double w_sm = settings.score_matching_weight / n;
  pool.parallel_for(chunk_count, [&](int chunk, int thread) {
    Eigen::VectorXd& g = scratch.chunk_gradients[chunk];
    g.setZero(p);
    GraspEnergyWorkspace& ws = scratch.workspaces[thread];
    inference::LogitGradientSinks sinks;
    sinks.parameters = &g;
    const int end = std::min(n, (chunk + 1) * settings.chunk_size);
    for (int i = chunk * settings.chunk_size; i < end; ++i) {
      const ScenePointIndex& index = item_index(data, batch[i], yaw[i]);
      const Pose pose = centre_pose(data, batch[i], yaw[i]);
      // d L_ap / d p = -1/2 dAP/dp for both heads.
      const double dl_dps = -0.5 * w_ap * d_ap_success[i], dl_dpf = -0.5 * w_ap * d_ap_failure[i];
      const double u_s = dl_dps * dps_da[2 * i] + dl_dpf * dpf_da[2 * i];
      const double u_f = dl_dps * dps_da[2 * i + 1] + dl_dpf * dpf_da[2 * i + 1];
      if (u_s != 0.0 || u_f != 0.0) {
        model.forward(index, pose, ap_sigma[i], ws);
        model.backward(index, pose, u_s, u_f, ws, sinks);
      }
      std::mt19937_64 rng(grasp::sample_stream_seed(step_seed, static_cast<std::uint64_t>(i)));
      uniform01(rng);  // the AP noise level and the yaw copy, drawn in pass 1
      rng();
      const ScoreMatchingNoise noise = draw_score_matching_noise(settings.score_k_min, settings.score_k_max, rng);
      item_score_loss[i] = score_matching_loss_and_gradient(model, index, pose, success[i] != 0, noise,
                                                            settings.finite_difference_step, w_sm, ws, &g);
    }
  });
  gradient->setZero(p);
  for (int c = 0; c < chunk_count; ++c) *gradient += scratch.chunk_gradients[c];
  for (int i = 0; i < n; ++i) loss.score_matching += item_score_loss[i];
  loss.score_matching /= n;
  loss.total = settings.score_matching_weight * loss.score_matching + w_ap * loss.average_precision;
  return loss;
}

std::vector<double> predict_success(const GraspEnergyModel& model, const TrainingData& data,
                                    const std::vector<TrainingItem>& items, double sigma, splat::ThreadPool& pool) {
  std::vector<GraspEnergyWorkspace> workspaces;
  for (int t = 0; t < pool.thread_count(); ++t) workspaces.emplace_back(model.architecture());
  std::vector<double> p(items.size());
  pool.parallel_for(static_cast<int>(items.size()), [&](int i, int thread) {
    const inference::GraspLogits a = model.forward(item_index(data, items[i]), centre_pose(data, items[i]), sigma, workspaces[thread]);
    p[i] = inference::evaluate_head(a.a_success, a.a_failure, model.log_temperature(), model.architecture().head).p_success;
  });
  return p;
}

ValidationFigures validate_model(const GraspEnergyModel& model, const TrainingData& data,
                                 const std::vector<TrainingItem>& items, double sigma, splat::ThreadPool& pool) {
  ValidationFigures f;
  f.item_count = static_cast<int>(items.size());
  if (items.empty()) return f;
  std::vector<GraspEnergyWorkspace> workspaces;
  for (int t = 0; t < pool.thread_count(); ++t) workspaces.emplace_back(model.architecture());
  std::vector<double> ps(items.size()), pf(items.size());
  pool.parallel_for(static_cast<int>(items.size()), [&](int i, int thread) {
    const inference::GraspLogits a = model.forward(item_index(data, items[i]), centre_pose(data, items[i]), sigma, workspaces[thread]);
    const auto h = inference::evaluate_head(a.a_success, a.a_failure, model.log_temperature(), model.architecture().head);
    ps[i] = h.p_success;
    pf[i] = h.p_failure;
  });
  std::vector<std::uint8_t> success(items.size()), failure(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    success[i] = item_success(data, items[i]) ? 1 : 0;
    failure[i] = 1 - success[i];
    f.mean_p_success += ps[i];
    f.success_rate += success[i];
  }
  f.mean_p_success /= items.size();
  f.success_rate /= items.size();
  f.ap_success = average_precision(ps, success);
  f.ap_failure = average_precision(pf, failure);
  f.ece_success = expected_calibration_error(ps, success, 15);
  return f;
}

void adam_update(const Eigen::VectorXd& gradient, double learning_rate, const TrainingSettings& settings, AdamState& state,
                 Eigen::VectorXd& parameters) {
  if (state.first_moment.size() != parameters.size()) {
    state.first_moment.setZero(parameters.size());
    state.second_moment.setZero(parameters.size());
    state.step = 0;
  }
  ++state.step;
  const double b1 = settings.adam_beta1, b2 = settings.adam_beta2;
  const double c1 = 1.0 - std::pow(b1, static_cast<double>(state.step));
  const double c2 = 1.0 - std::pow(b2, static_cast<double>(state.step));
  for (Eigen::Index i = 0; i < parameters.size(); ++i) {
    const double g = gradient(i);
    state.first_moment(i) = b1 * state.first_moment(i) + (1.0 - b1) * g;
    state.second_moment(i) = b2 * state.second_moment(i) + (1.0 - b2) * g * g;
    const double m_hat = state.first_moment(i) / c1, v_hat = state.second_moment(i) / c2;
    parameters(i) -= learning_rate * m_hat / (std::sqrt(v_hat) + settings.adam_epsilon);
  }
}

GraspTrainer::GraspTrainer(const TrainingSettings& settings, const TrainingData& data, GraspEnergyModel model)
    : settings_(settings), data_(data), model_(std::move(model)) {
  settings_.validate();
  train_items_ = data_.items(Split::kTrain);
  int positives = 0;
  for (const auto& it : train_items_) positives += item_success(data_, it) ? 1 : 0;
  if (positives == 0 || positives == static_cast<int>(train_items_.size()))
    throw std::invalid_argument("GraspTrainer: the training split needs both successes and failures");
  std::vector<TrainingItem> validation = data_.items(Split::kValidation);
  if (settings_.max_validation_items > 0 && static_cast<int>(validation.size()) > settings_.max_validation_items) {
    const double stride = static_cast<double>(validation.size()) / settings_.max_validation_items;
    for (int i = 0; i < settings_.max_validation_items; ++i)
      validation_items_.push_back(validation[static_cast<std::size_t>(i * stride)]);
  } else {
    validation_items_ = std::move(validation);
  }
}

EpochRecord GraspTrainer::run_epoch(splat::ThreadPool& pool) {
  const auto start = std::chrono::steady_clock::now();
  const int epoch = epochs_done_;  // 0-based
  // Fisher-Yates from the raw generator bits: the same order with every standard library.
  std::vector<TrainingItem> order = train_items_;
  std::mt19937_64 rng(grasp::sample_stream_seed(settings_.seed, 0x5eed0000ull + static_cast<std::uint64_t>(epoch)));
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng() % i]);
  double lr = settings_.learning_rate;
  if (settings_.decay_every_epochs > 0) lr *= std::pow(settings_.learning_rate_decay, epoch / settings_.decay_every_epochs);

  EpochRecord record;
  record.epoch = epoch + 1;
  int steps = 0;
  const int n = static_cast<int>(order.size());
  std::vector<TrainingItem> batch;
  for (int begin = 0; begin + 1 < n; begin += settings_.batch_size) {  // a last batch of one item is dropped
    const int end = std::min(n, begin + settings_.batch_size);
    batch.assign(order.begin() + begin, order.begin() + end);
    const std::uint64_t step_seed = grasp::sample_stream_seed(settings_.seed, static_cast<std::uint64_t>(adam_.step));
    const BatchLoss loss = batch_loss_and_gradient(model_, data_, batch, settings_, step_seed, pool, scratch_, &gradient_);
    adam_update(gradient_, lr, settings_, adam_, model_.mutable_parameters());
    record.loss += loss.total;
    record.score_matching_loss += loss.score_matching;
    record.average_precision_loss += loss.average_precision;
    ++steps;
  }
  if (steps > 0) {
    record.loss /= steps;
    record.score_matching_loss /= steps;
    record.average_precision_loss /= steps;
  }
  const ValidationFigures v = validate_model(model_, data_, validation_items_, noise_sigma(settings_.validation_k), pool);
  record.validation_ap_success = v.ap_success;
  record.validation_ece_success = v.ece_success;
  record.validation_ap_failure = v.ap_failure;
  record.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  history_.push_back(record);
  ++epochs_done_;
  return record;
}

namespace {
constexpr const char* kCheckpointMagic = "agdds-grasp-training-checkpoint";

void write_doubles(std::ofstream& out, const Eigen::VectorXd& v) {
  out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(double)));
}
void read_doubles(std::ifstream& in, Eigen::VectorXd& v, const std::string& path) {
  in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(double)));
  if (!in) throw std::runtime_error(path + ": checkpoint truncated");
}
}  // namespace

void GraspTrainer::save_checkpoint(const std::string& path) const {
  nlohmann::json header = {{"epochs_done", epochs_done_}, {"adam_step", adam_.step},
                           {"parameter_count", model_.parameter_count()}, {"training_set_hash", data_.hash},
                           {"seed", settings_.seed}, {"settings", settings_.fingerprint()}};
  nlohmann::json history = nlohmann::json::array();
  for (const EpochRecord& r : history_)
    history.push_back({r.epoch, r.loss, r.score_matching_loss, r.average_precision_loss, r.validation_ap_success,
                       r.validation_ece_success, r.validation_ap_failure, r.seconds});
  header["history"] = history;
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(temporary + ": cannot write checkpoint");
    out << kCheckpointMagic << '\n' << header.dump() << '\n';
    write_doubles(out, model_.parameters());
    const bool has_moments = adam_.first_moment.size() == model_.parameter_count();
    write_doubles(out, has_moments ? adam_.first_moment : Eigen::VectorXd::Zero(model_.parameter_count()));
    write_doubles(out, has_moments ? adam_.second_moment : Eigen::VectorXd::Zero(model_.parameter_count()));
    if (!out.flush()) throw std::runtime_error(temporary + ": write failed");
  }
  std::filesystem::rename(temporary, path);
}

void GraspTrainer::load_checkpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open checkpoint");
  std::string magic, line;
  std::getline(in, magic);
  if (magic != kCheckpointMagic) throw std::runtime_error(path + ": not a grasp training checkpoint");
  std::getline(in, line);
  const nlohmann::json header = nlohmann::json::parse(line);
  if (header.at("training_set_hash").get<std::string>() != data_.hash)
    throw std::runtime_error(path + ": checkpoint of another training set (" + header.at("training_set_hash").get<std::string>() +
                             " vs " + data_.hash + ")");
  if (header.at("parameter_count").get<int>() != model_.parameter_count())
    throw std::runtime_error(path + ": checkpoint has " + std::to_string(header.at("parameter_count").get<int>()) +
                             " parameters, the model " + std::to_string(model_.parameter_count()));
  if (header.at("seed").get<std::uint64_t>() != settings_.seed)
    throw std::runtime_error(path + ": checkpoint of seed " + std::to_string(header.at("seed").get<std::uint64_t>()));
  if (header.at("settings").get<std::string>() != settings_.fingerprint())
    throw std::runtime_error(path + ": checkpoint of other settings (" + header.at("settings").get<std::string>() + " vs " +
                             settings_.fingerprint() + ")");
  const int p = model_.parameter_count();
  Eigen::VectorXd params(p), m(p), v(p);
  read_doubles(in, params, path);
  read_doubles(in, m, path);
  read_doubles(in, v, path);
  model_.mutable_parameters() = params;
  adam_.first_moment = m;
  adam_.second_moment = v;
  adam_.step = header.at("adam_step").get<std::int64_t>();
  epochs_done_ = header.at("epochs_done").get<int>();
  history_.clear();
  for (const auto& r : header.at("history")) {
    EpochRecord e;
    e.epoch = r[0];
    e.loss = r[1];
    e.score_matching_loss = r[2];
    e.average_precision_loss = r[3];
    e.validation_ap_success = r[4];
    e.validation_ece_success = r[5];
    e.validation_ap_failure = r[6];
    e.seconds = r[7];
    history_.push_back(e);
  }
}

}  // namespace agdds::grasp_training
