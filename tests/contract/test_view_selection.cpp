// Contract of view_selection_service as a real process: a real small map, its H_D and an entropy
// gradient in on the mapping and inference topics, depth frames on arm_sim's topic, and view
// selections out for every method; every bad request refused with its reason, the service READY
// afterwards.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "agdds/dds/request_reply.hpp"
#include "agdds/msg_convert/convert.hpp"
#include "agdds/msg_convert/map_convert.hpp"
#include "agdds/service_clients/service_clients.hpp"
#include "agdds/splat/splat_renderer.hpp"
#include "agdds/testing/contract_harness.hpp"
#include "agdds/views/candidate_views.hpp"

namespace agdds {
namespace {

using dds::Millis;

const Eigen::Vector3d kTarget(0.5, 0.0, 0.05);
const camera::PinholeCamera kTrainCamera = camera::PinholeCamera::from_horizontal_fov(160, 120, M_PI / 2);

// n_target target Gaussians in a 4 cm ball at kTarget on n_table table Gaussians (a 0.3 m square
// at z = 0): 300 + 500 for the contract, 2000 + 8000 for the timing.
splat::GaussianMap small_map(int n_target = 300, int n_table = 500) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1, 1);
  splat::GaussianMap map;
  map.set_zero(n_target + n_table);
  for (int i = 0; i < n_target; ++i) {
    Eigen::Vector3f d(u(rng), u(rng), u(rng));
    d = 0.04f * d.normalized() * std::abs(u(rng));
    map.means.row(i) = (kTarget.cast<float>() + d).transpose();
    map.target_logits(i) = 4.0f;
  }
  for (int i = n_target; i < map.size(); ++i) {
    map.means.row(i) << 0.5f + 0.15f * u(rng), 0.15f * u(rng), 0.0f;
    map.target_logits(i) = -4.0f;
  }
  map.opacity_logits.setConstant(3.0f);
  map.log_scales.setConstant(std::log(n_table > 1000 ? 0.003f : 0.006f));
  map.colors.setConstant(0.2f);
  return map;
}

std::vector<geometry::Pose> fixed_views() { return views::episode_fixed_views(kTarget, 2, 0.4, M_PI / 4); }

msg::GaussianMap map_msg(const splat::GaussianMap& map, const std::string& episode, std::uint64_t version) {
  msg::GaussianMap m;
  m.episode_id(episode);
  m.map_version(version);
  m.view_ids({0, 1});
  msg_convert::fill_map_arrays(map, m);
  return m;
}

// H_D: splat's Fisher of the two fixed views, as mapping computes it.
msg::FisherDiagonal fisher_msg(const splat::GaussianMap& map, const std::string& episode, std::uint64_t version) {
  splat::SplatRenderer renderer;
  splat::FisherAccumulator acc(map.size());
  for (const auto& v : fixed_views()) {
    splat::FisherDiagonal h;
    renderer.fisher_means(map, kTrainCamera, v, {}, h);
    acc.add_view(h);
  }
  msg::FisherDiagonal f;
  f.episode_id(episode);
  f.map_version(version);
  f.num_gaussians(map.size());
  f.view_ids({0, 1});
  for (int i = 0; i < map.size(); ++i)
    for (int c = 0; c < 3; ++c) f.h_means().push_back(static_cast<float>(acc.total().means(i, c)));
  return f;
}

// d eta / d means on (up to 1024 of) the target Gaussians only (as sparse as the inference service's).
msg::EntropyGradient gradient_msg(const splat::GaussianMap& map, const std::string& episode, std::uint64_t version) {
  std::mt19937 rng(3);
  std::normal_distribution<float> n(0, 1);
  msg::EntropyGradient g;
  g.reply().status(msg::STATUS_OK);
  g.episode_id(episode);
  g.map_version(version);
  g.num_gaussians(map.size());
  for (int i = 0; i < map.size(); ++i) {
    if (map.target_logits(i) <= 0 || g.indices().size() >= 1024) continue;
    g.indices().push_back(i);
    for (int c = 0; c < 3; ++c) g.grad_means().push_back(n(rng));
  }
  return g;
}

// A rendered depth frame of the map from fixed view `id` (the breyer method's views taken).
msg::RgbdFrame frame_msg(const splat::GaussianMap& map, const std::string& episode, std::uint32_t id) {
  splat::SplatRenderer renderer;
  splat::RenderImages img;
  const geometry::Pose pose = fixed_views()[id];
  renderer.render(map, kTrainCamera, pose, img);
  msg::RgbdFrame f;
  f.episode_id(episode);
  f.view_id(id);
  f.intrinsics(msg_convert::to_msg(kTrainCamera));
  f.camera_pose(msg_convert::to_msg(pose));
  const int n = img.pixel_count();
  f.rgb().assign(3 * n, 100);
  f.depth_m().assign(img.depth_m.begin(), img.depth_m.end());
  f.target_mask().assign(n, 0);
  f.instance_ids().assign(n, 1);
  return f;
}

class ViewSelectionContract : public ::testing::Test {
 protected:
  void SetUp() override {
    dds::DdsOptions o;
    o.domain_id = domain_.id();
    node_ = std::make_unique<dds::Node>("view_selection_contract", o);
    status_ = std::make_unique<dds::Reader<msg::ServiceStatus>>(*node_, dds::topics::service_status());
    maps_ = std::make_unique<dds::Writer<msg::GaussianMap>>(*node_, dds::topics::gaussian_map());
    fishers_ = std::make_unique<dds::Writer<msg::FisherDiagonal>>(*node_, dds::topics::fisher_diagonal());
    gradients_ = std::make_unique<dds::Writer<msg::EntropyGradient>>(*node_, dds::topics::entropy_gradient());
    frames_ = std::make_unique<dds::Writer<msg::RgbdFrame>>(*node_, dds::topics::rgbd_frames());
    service_clients::ServiceTimeouts timeouts;
    timeouts.discovery_s = 10;
    client_ = std::make_unique<service_clients::ViewSelectionClient>(*node_, timeouts);
    service_ = std::make_unique<testing::ServiceProcess>(AGDDS_BIN_VIEW_SELECTION_SERVICE, "view_selection", domain_.id(),
                                                         std::vector<std::string>{"--wait-s", "2"});
    std::string why;
    ASSERT_TRUE(service_->wait_ready(*status_, Millis(30000), &why)) << why;
    ASSERT_TRUE(maps_->wait_for_readers(1, Millis(10000)));
    ASSERT_TRUE(fishers_->wait_for_readers(1, Millis(10000)));
    ASSERT_TRUE(gradients_->wait_for_readers(1, Millis(10000)));
    ASSERT_TRUE(frames_->wait_for_readers(1, Millis(10000)));
  }
  void TearDown() override {
    if (service_) {
      EXPECT_EQ(service_->stop(), 0);
    }
  }
  // Version `version` of "ep1": map + H_D, and the gradient unless told otherwise.
  void publish_version(std::uint64_t version, bool gradient = true) { publish_version(map_, version, gradient); }
  void publish_version(const splat::GaussianMap& map, std::uint64_t version, bool gradient) {
    ASSERT_TRUE(fishers_->write(fisher_msg(map, "ep1", version)));
    ASSERT_TRUE(maps_->write(map_msg(map, "ep1", version)));
    if (gradient) {
      ASSERT_TRUE(gradients_->write(gradient_msg(map, "ep1", version)));
    }
  }
  void publish_frames() { publish_frames(map_); }
  void publish_frames(const splat::GaussianMap& map) {
    for (std::uint32_t id : {0u, 1u}) ASSERT_TRUE(frames_->write(frame_msg(map, "ep1", id)));
  }
  static msg::ViewSelectRequest request(msg::ViewMethod method, std::uint64_t version,
                                        const Eigen::Vector3d& centre = kTarget, const std::string& episode = "ep1") {
    msg::ViewSelectRequest r;
    r.episode_id(episode);
    r.map_version(version);
    r.method(method);
    r.max_candidates(0);  // 192
    r.seed(7);
    r.target_center(msg_convert::to_msg(centre));
    r.lambda(0);  // 1e-4
    return r;
  }
  Expected<msg::ViewSelectReply> select(const msg::ViewSelectRequest& r) { return client_->select_view(r); }
  void expect_refused(const msg::ViewSelectRequest& r, msg::ReplyStatus status, const std::string& text) {
    const auto rep = select(r);
    ASSERT_FALSE(rep) << "expected a refusal containing: " << text;
    EXPECT_EQ(rep.failure().status, status) << rep.failure().reason;
    EXPECT_NE(rep.failure().reason.find(text), std::string::npos) << rep.failure().reason;
    EXPECT_EQ(rep.failure().reason.rfind("view_selection refused (", 0), 0u) << "an error reply, named: " << rep.failure().reason;
  }
  // The checks every active selection's reply passes.
  static void expect_well_formed(const msg::ViewSelectReply& rep, bool positive_best) {
    ASSERT_EQ(rep.candidates().size(), 192u);
    int reachable = 0;
    double best = -1;
    std::uint32_t best_i = 0;
    for (std::uint32_t i = 0; i < rep.candidates().size(); ++i) {
      const msg::ViewCandidate& c = rep.candidates()[i];
      EXPECT_TRUE(std::isfinite(c.score()));
      EXPECT_GE(c.score(), 0.0);
      const Eigen::Vector3d p = msg_convert::to_eigen(c.camera_pose().position());
      EXPECT_GE((p - kTarget).norm(), 0.3 - 1e-6);
      EXPECT_LE((p - kTarget).norm(), 0.5 + 1e-6);
      if (!c.reachable()) {
        EXPECT_EQ(c.score(), 0.0);
        continue;
      }
      ++reachable;
      if (c.score() > best) best = c.score(), best_i = i;
    }
    EXPECT_GT(reachable, 96) << "most views around a target in front of the arm are reachable";
    EXPECT_LT(reachable, 192) << "seed 7 draws some the arm cannot take";
    EXPECT_EQ(rep.best().candidate_index(), best_i) << "the best is the argmax of the reachable scores";
    EXPECT_EQ(rep.best().score(), best);
    EXPECT_EQ(rep.best().camera_pose().position().x(), rep.candidates()[best_i].camera_pose().position().x());
    if (positive_best) {
      EXPECT_GT(best, 0.0);
    }
    EXPECT_GT(rep.compute_time_s(), 0.0);
  }
  static void expect_same(const msg::ViewSelectReply& a, const msg::ViewSelectReply& b) {
    ASSERT_EQ(a.candidates().size(), b.candidates().size());
    for (std::size_t i = 0; i < a.candidates().size(); ++i) {
      EXPECT_EQ(a.candidates()[i].score(), b.candidates()[i].score()) << i;
      EXPECT_EQ(a.candidates()[i].reachable(), b.candidates()[i].reachable()) << i;
      EXPECT_EQ(a.candidates()[i].camera_pose().orientation().w(), b.candidates()[i].camera_pose().orientation().w());
    }
    EXPECT_EQ(a.best().candidate_index(), b.best().candidate_index());
    EXPECT_EQ(a.best().score(), b.best().score());
  }

  splat::GaussianMap map_ = small_map();
  testing::DomainLease domain_;
  std::unique_ptr<dds::Node> node_;
  std::unique_ptr<dds::Reader<msg::ServiceStatus>> status_;
  std::unique_ptr<dds::Writer<msg::GaussianMap>> maps_;
  std::unique_ptr<dds::Writer<msg::FisherDiagonal>> fishers_;
  std::unique_ptr<dds::Writer<msg::EntropyGradient>> gradients_;
  std::unique_ptr<dds::Writer<msg::RgbdFrame>> frames_;
  std::unique_ptr<service_clients::ViewSelectionClient> client_;
  std::unique_ptr<testing::ServiceProcess> service_;
};

TEST_F(ViewSelectionContract, EveryMethodScores192CandidatesAndRepliesTheArgmaxDeterministically) {
  publish_frames();
  publish_version(1);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  for (msg::ViewMethod m : {msg::VIEW_INFORMATION_GAIN, msg::VIEW_FISHER_RF, msg::VIEW_RANDOM, msg::VIEW_BREYER}) {
    SCOPED_TRACE(static_cast<int>(m));
    const auto r = select(request(m, 1));
    ASSERT_TRUE(r.ok()) << r.failure().reason;
    EXPECT_EQ(r->map_version(), 1u);
    EXPECT_EQ(r->method(), m);
    expect_well_formed(*r, true);
    std::printf("[ figures  ] method %d: best candidate %u, score %.6g, %.3f s\n", static_cast<int>(m),
                r->best().candidate_index(), r->best().score(), r->compute_time_s());
    const auto again = select(request(m, 1));
    ASSERT_TRUE(again.ok());
    expect_same(*r, *again);
  }
  // DESCRIBE: the settings, what is held and the last selection.
  dds::Client<msg::ServiceCommandRequest, msg::ServiceCommandReply> commands(
      *node_, dds::topics::service_command_request(), dds::topics::service_command_reply());
  ASSERT_TRUE(commands.wait_for_server(Millis(10000)));
  msg::ServiceCommandRequest describe;
  describe.service_name("view_selection");
  describe.command(msg::COMMAND_DESCRIBE);
  const auto d = commands.call(describe, Millis(10000));
  ASSERT_TRUE(d.ok()) << d.error;
  const std::string info = d.reply->info().to_string();
  EXPECT_LT(info.size(), 2000u) << info;
  const nlohmann::json j = nlohmann::json::parse(info);
  EXPECT_EQ(j.at("threads"), 2);
  EXPECT_EQ(j.at("hv_camera").at("width"), 160);
  EXPECT_EQ(j.at("maps").at("ep1").at("fisher"), nlohmann::json::array({1}));
  EXPECT_EQ(j.at("gradients").at("ep1"), nlohmann::json::array({1}));
  EXPECT_EQ(j.at("depth_views").at("view_ids"), nlohmann::json::array({0, 1}));
  EXPECT_EQ(j.at("last_selection").at("method"), "breyer");
  EXPECT_EQ(j.at("selections"), 8);
  std::printf("[ figures  ] DESCRIBE (%zu characters): %s\n", info.size(), info.c_str());

  // fixed: no active view; OK with no candidates and candidate_index 0xFFFFFFFF.
  const auto fixed = select(request(msg::VIEW_FIXED, 1));
  ASSERT_TRUE(fixed.ok()) << fixed.failure().reason;
  EXPECT_TRUE(fixed->candidates().empty());
  EXPECT_EQ(fixed->best().candidate_index(), 0xFFFFFFFFu);
  EXPECT_EQ(fixed->best().score(), 0.0);
}

TEST_F(ViewSelectionContract, AMapAndGradientArrivingJustAfterTheRequestAreAwaited) {
  std::thread late([this] {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    publish_version(3);
  });
  const auto r = select(request(msg::VIEW_INFORMATION_GAIN, 3));
  late.join();
  ASSERT_TRUE(r.ok()) << r.failure().reason;
  expect_well_formed(*r, true);
}

TEST_F(ViewSelectionContract, BadRequestsAreRefusedWithTheirReasonsAndTheServiceStaysReady) {
  expect_refused(request(msg::VIEW_INFORMATION_GAIN, 1), msg::STATUS_NOT_FOUND, "no map of episode 'ep1'");
  publish_version(1);
  publish_version(2, false);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  expect_refused(request(msg::VIEW_INFORMATION_GAIN, 7), msg::STATUS_NOT_FOUND, "newest: 2");
  expect_refused(request(msg::VIEW_FISHER_RF, 1, kTarget, "other"), msg::STATUS_NOT_FOUND, "no map of episode 'other'");
  expect_refused(request(msg::VIEW_INFORMATION_GAIN, 1, kTarget, ""), msg::STATUS_INVALID_ARGUMENT, "episode_id is empty");
  expect_refused(request(msg::VIEW_INFORMATION_GAIN, 1, Eigen::Vector3d(NAN, 0, 0)), msg::STATUS_INVALID_ARGUMENT,
                 "not finite");
  msg::ViewSelectRequest negative = request(msg::VIEW_INFORMATION_GAIN, 1);
  negative.lambda(-1);
  expect_refused(negative, msg::STATUS_INVALID_ARGUMENT, "lambda");
  msg::ViewSelectRequest many = request(msg::VIEW_RANDOM, 1);
  many.max_candidates(100000);
  expect_refused(many, msg::STATUS_INVALID_ARGUMENT, "max_candidates");
  expect_refused(request(msg::VIEW_INFORMATION_GAIN, 1, Eigen::Vector3d(3.0, 0, 0.05)), msg::STATUS_UNREACHABLE,
                 "192 x outside the workspace");
  expect_refused(request(msg::VIEW_INFORMATION_GAIN, 2), msg::STATUS_FAILED_PRECONDITION, "with_entropy_gradient");
  expect_refused(request(msg::VIEW_BREYER, 2), msg::STATUS_FAILED_PRECONDITION, "no depth frame");
  // A gradient for another map size.
  msg::EntropyGradient wrong = gradient_msg(map_, "ep1", 2);
  wrong.num_gaussians(10);
  ASSERT_TRUE(gradients_->write(wrong));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  expect_refused(request(msg::VIEW_INFORMATION_GAIN, 2), msg::STATUS_INVALID_ARGUMENT, "for 10 Gaussians");
  // Still serving, and READY.
  const auto ok = select(request(msg::VIEW_INFORMATION_GAIN, 1));
  ASSERT_TRUE(ok.ok()) << ok.failure().reason;
  expect_well_formed(*ok, true);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  std::optional<msg::ServiceStatus> last;
  for (auto& s : status_->take_all())
    if (s.service_name().to_string() == "view_selection") last = s;
  ASSERT_TRUE(last);
  EXPECT_EQ(last->state(), msg::SERVICE_READY);
  EXPECT_TRUE(service_->child().running());
}

// Frames of a camera with another field of view than the service's H_v camera: the service says so
// once for that episode, naming the flag; frames that match (ep1 above) say nothing.
TEST_F(ViewSelectionContract, FramesOfAnotherFieldOfViewAreReportedWithTheFlagToSet) {
  const std::string before = service_->log_tail();
  EXPECT_EQ(before.find("degree camera"), std::string::npos) << before;
  msg::RgbdFrame f = frame_msg(map_, "narrow", 0);
  f.intrinsics(msg_convert::to_msg(camera::PinholeCamera::from_horizontal_fov(160, 120, 65 * M_PI / 180)));
  ASSERT_TRUE(frames_->write(f));
  EXPECT_TRUE(testing::wait_for_log(service_->child(), "come from a 65.0 degree camera, H_v uses 90.0 degrees: start "
                                                       "view_selection with --hfov-deg 65.0",
                                    dds::Millis(10000)))
      << service_->log_tail();
  EXPECT_TRUE(service_->child().running());
}

// The figures of docs/view_selection.md: one selection of 192 candidates per method on a map of
// 10000 Gaussians (2000 on the target), J on 1024 of them, H_D and depth from the two fixed views;
// the service's own log line per selection splits the time into reachability and scoring.
TEST_F(ViewSelectionContract, TimingOfEachMethodOnA10kGaussianMap) {
  const splat::GaussianMap big = small_map(2000, 8000);
  publish_frames(big);
  publish_version(big, 1, true);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  for (msg::ViewMethod m : {msg::VIEW_INFORMATION_GAIN, msg::VIEW_FISHER_RF, msg::VIEW_BREYER, msg::VIEW_RANDOM}) {
    const auto r = select(request(m, 1));
    ASSERT_TRUE(r.ok()) << r.failure().reason;
    expect_well_formed(*r, true);
  }
  std::istringstream log(service_->log_tail());
  for (std::string line; std::getline(log, line);)
    if (line.find(" chose candidate ") != std::string::npos) std::printf("[ figures  ] %s\n", line.c_str());
}

}  // namespace
}  // namespace agdds
