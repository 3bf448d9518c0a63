// Contract of inference_service as a real process: maps in on the mapping topic, grasp sets and
// entropy gradients out, and every bad input refused with its reason. The model is a randomly
// initialised one written by the test (the contract is the service's, not the weights').
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <thread>

#include "agdds/service_clients/service_clients.hpp"
#include "agdds/inference/grasp_model_file.hpp"
#include "agdds/msg_convert/convert.hpp"
#include "agdds/msg_convert/map_convert.hpp"
#include "agdds/testing/contract_harness.hpp"

namespace agdds {
namespace {

using dds::Millis;

// A 6 cm box of target Gaussians on a table of background Gaussians, at (0.5, 0, 0).
msg::GaussianMap box_on_table_map(const std::string& episode, std::uint64_t version, bool with_target = true) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1, 1);
  splat::GaussianMap map;
  const int n_target = 1500, n_table = 6000;
  map.set_zero(n_target + n_table);
  for (int i = 0; i < n_target; ++i) {
    map.means.row(i) << 0.5f + 0.03f * u(rng), 0.03f * u(rng), 0.03f + 0.03f * u(rng);
    map.target_logits(i) = with_target ? 4.0f : -4.0f;
  }
  for (int i = n_target; i < n_target + n_table; ++i) {
    map.means.row(i) << 0.5f + 0.25f * u(rng), 0.25f * u(rng), 0.0f;
    map.target_logits(i) = -4.0f;
  }
  map.opacity_logits.setConstant(3.0f);
  map.log_scales.setConstant(std::log(0.003f));
  msg::GaussianMap m;
  m.episode_id(episode);
  m.map_version(version);
  m.view_ids({0, 1});
  msg_convert::fill_map_arrays(map, m);
  return m;
}

class InferenceContract : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::make_temp_dir("inference_contract");
    model_path_ = dir_ + "/random.agm";
    inference::save_grasp_model(model_path_, inference::GraspEnergyModel(inference::GraspEnergyArchitecture{}, 7),
                                "test", "contract test: random initialisation");
    dds::DdsOptions o;
    o.domain_id = domain_.id();
    node_ = std::make_unique<dds::Node>("inference_contract", o);
    status_ = std::make_unique<dds::Reader<msg::ServiceStatus>>(*node_, dds::topics::service_status());
    maps_ = std::make_unique<dds::Writer<msg::GaussianMap>>(*node_, dds::topics::gaussian_map());
    gradients_ = std::make_unique<dds::Reader<msg::EntropyGradient>>(*node_, dds::topics::entropy_gradient(), nullptr, 8);
    service_clients::ServiceTimeouts timeouts;
    timeouts.discovery_s = 10;
    timeouts.inference_s = 60;
    client_ = std::make_unique<service_clients::InferenceClient>(*node_, timeouts);
  }
  void start(const std::string& model, double wait_s = 1.0) {
    service_ = std::make_unique<testing::ServiceProcess>(
        AGDDS_BIN_INFERENCE_SERVICE, "inference", domain_.id(),
        std::vector<std::string>{"--model", model, "--wait-s", std::to_string(wait_s)});
  }
  void start_ready(double wait_s = 1.0) {
    start(model_path_, wait_s);
    std::string why;
    ASSERT_TRUE(service_->wait_ready(*status_, Millis(30000), &why)) << why;
    ASSERT_TRUE(maps_->wait_for_readers(1, Millis(10000)));
    ASSERT_TRUE(gradients_->wait_for_writers(1, Millis(10000)));
  }
  void publish(const msg::GaussianMap& m) {
    ASSERT_TRUE(maps_->write(m));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the service stores it on its listener thread
  }
  Expected<msg::GraspSet> sample(const std::string& episode, std::uint64_t version, std::uint32_t n = 64,
                                        std::uint32_t steps = 20, std::uint32_t fit = 10, bool gradient = false) {
    msg::GraspSampleRequest r;
    r.episode_id(episode);
    r.map_version(version);
    r.num_grasps(n);
    r.langevin_steps(steps);
    r.fit_steps(fit);
    r.seed(3);
    r.with_entropy_gradient(gradient);
    return client_->sample_grasps(r);
  }
  void expect_refused(const Expected<msg::GraspSet>& r, msg::ReplyStatus status, const std::string& text) {
    ASSERT_FALSE(r) << "expected a refusal containing: " << text;
    EXPECT_EQ(r.failure().status, status) << r.failure().reason;
    EXPECT_NE(r.failure().reason.find(text), std::string::npos) << r.failure().reason;
    EXPECT_EQ(r.failure().reason.rfind("inference refused (", 0), 0u) << "an error reply, named: " << r.failure().reason;
  }

  testing::DomainLease domain_;
  std::string dir_, model_path_;
  std::unique_ptr<dds::Node> node_;
  std::unique_ptr<dds::Reader<msg::ServiceStatus>> status_;
  std::unique_ptr<dds::Writer<msg::GaussianMap>> maps_;
  std::unique_ptr<dds::Reader<msg::EntropyGradient>> gradients_;
  std::unique_ptr<service_clients::InferenceClient> client_;
  std::unique_ptr<testing::ServiceProcess> service_;
};

TEST_F(InferenceContract, GivenAMapThenASortedGraspSetAndItsEntropyGradientComeBack) {
  start_ready();
  publish(box_on_table_map("ep1", 1));
  const auto r = sample("ep1", 1, 64, 20, 10, true);
  ASSERT_TRUE(r.ok()) << r.failure().reason;
  const msg::GraspSet& set = *r;
  ASSERT_EQ(set.grasps().size(), 64u);
  EXPECT_EQ(set.map_version(), 1u);
  EXPECT_GT(set.compute_s(), 0.0);
  EXPECT_EQ(set.grasp_model().to_string(), "test") << "the training-set hash of the weights file it loaded";
  double eta = 0;
  for (std::size_t i = 0; i < set.grasps().size(); ++i) {
    const msg::Grasp& g = set.grasps()[i];
    if (i > 0) {
      EXPECT_LE(g.p_success(), set.grasps()[i - 1].p_success()) << "sorted by p_S";
    }
    EXPECT_GE(g.p_success(), 0.0);
    EXPECT_LE(g.p_success() + g.p_failure(), 1.0 + 1e-9);
    EXPECT_GE(g.width_m(), 0.0);
    eta += g.entropy();
  }
  EXPECT_NEAR(set.mean_entropy(), eta / 64, 1e-6);
  // The same request again: the same grasps (seeded).
  const auto again = sample("ep1", 1, 64, 20, 10, false);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->grasps()[0].pose().position().x(), set.grasps()[0].pose().position().x());

  const std::optional<msg::EntropyGradient> got = gradients_->take(Millis(5000));
  ASSERT_TRUE(got) << "the gradient was asked for";
  EXPECT_TRUE(gradients_->take_all().empty()) << "only the request that asked for it publishes one";
  const msg::EntropyGradient& g = *got;
  EXPECT_EQ(g.map_version(), 1u);
  EXPECT_EQ(g.num_gaussians(), 7500u);
  ASSERT_GT(g.indices().size(), 100u);
  EXPECT_EQ(g.grad_means().size(), 3 * g.indices().size());
  EXPECT_NEAR(g.mean_entropy(), set.mean_entropy(), 1e-9);
  double norm = 0;
  for (float v : g.grad_means()) norm += std::abs(v);
  EXPECT_GT(norm, 0.0) << "the entropy depends on the means";
  for (auto i : g.indices()) EXPECT_LT(i, 7500u);
}

TEST_F(InferenceContract, BadRequestsAreRefusedWithTheirReasons) {
  start_ready();
  expect_refused(sample("ep1", 1), msg::STATUS_NOT_FOUND, "no map of episode 'ep1' received within 1 s");
  publish(box_on_table_map("ep1", 1));
  publish(box_on_table_map("ep1", 2, false));
  expect_refused(sample("ep1", 7), msg::STATUS_NOT_FOUND, "is not here within 1 s (newest: 2");
  expect_refused(sample("other", 1), msg::STATUS_NOT_FOUND, "no map of episode 'other'");
  expect_refused(sample("", 1), msg::STATUS_INVALID_ARGUMENT, "episode_id is empty");
  expect_refused(sample("ep1", 1, 0), msg::STATUS_INVALID_ARGUMENT, "num_grasps must be in 1..4096");
  expect_refused(sample("ep1", 1, 5000), msg::STATUS_INVALID_ARGUMENT, "num_grasps must be in 1..4096");
  expect_refused(sample("ep1", 1, 8, 0), msg::STATUS_INVALID_ARGUMENT, "langevin_steps");
  expect_refused(sample("ep1", 2), msg::STATUS_INVALID_ARGUMENT, "no target Gaussians");
  // A map with NaN is not stored (logged): asking for it finds nothing.
  msg::GaussianMap bad = box_on_table_map("ep1", 3);
  bad.means()[4] = std::nanf("");
  publish(bad);
  expect_refused(sample("ep1", 3), msg::STATUS_NOT_FOUND, "newest: 2");
  // Still serving after all of that.
  EXPECT_TRUE(sample("ep1", 1, 8, 5, 2).ok());
  EXPECT_EQ(service_->stop(), 0);
}

// DDS does not order the map topic against the request topic: a request may arrive before the map
// it names. It waits for it (--wait-s) instead of failing the episode; an older version than the
// newest held is stale and refused at once.
TEST_F(InferenceContract, ARequestThatOvertakesItsMapIsAnsweredOnceTheMapArrives) {
  start_ready(20.0);
  publish(box_on_table_map("ep1", 1));
  std::thread late_map([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    EXPECT_TRUE(maps_->write(box_on_table_map("ep1", 2)));
  });
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = sample("ep1", 2, 16, 10, 5);
  const double waited_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  late_map.join();
  ASSERT_TRUE(r.ok()) << r.failure().reason;
  EXPECT_EQ(r->map_version(), 2u);
  EXPECT_GE(waited_s, 1.4) << "answered before the map was published";
  EXPECT_LT(waited_s, 15.0) << "the request should end once the map is there, not at the wait's end";
  // A version older than the newest held will not come: refused at once, without the wait.
  publish(box_on_table_map("ep1", 5));
  const auto t1 = std::chrono::steady_clock::now();
  expect_refused(sample("ep1", 4), msg::STATUS_NOT_FOUND, "map version 4 of episode 'ep1' is not here (newest: 5");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(), 10.0)
      << "a stale version waited for the 20 s";
  EXPECT_EQ(service_->stop(), 0);
}

TEST_F(InferenceContract, GivenAWeightsFileThatDoesNotLoadThenTheServiceExitsWithTheReason) {
  const std::string broken = dir_ + "/broken.agm";
  { std::ofstream(broken) << "agdds-grasp-model\n{\"format_version\": 99}\n"; }
  start(broken);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (service_->child().running() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_FALSE(service_->child().running());
  EXPECT_NE(service_->log_tail().find("broken.agm"), std::string::npos) << service_->log_tail();
}

}  // namespace
}  // namespace agdds
