// Contract of arm_sim_service as a real process: seeded scenes, camera moves with RGB-D frames,
// and clear refusals of bad requests.
#include <gtest/gtest.h>

#include <cstdio>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <future>
#include <iterator>

#include "agdds/geometry/se3.hpp"
#include "agdds/msg_convert/convert.hpp"
#include "agdds/service_clients/service_clients.hpp"
#include "agdds/testing/contract_harness.hpp"

namespace agdds {
namespace {

using dds::Millis;

class ArmSimContract : public ::testing::Test {
 protected:
  void SetUp() override {
    dds::DdsOptions o;
    o.domain_id = domain_.id();
    node_ = std::make_unique<dds::Node>("arm_sim_contract", o);
    status_ = std::make_unique<dds::Reader<msg::ServiceStatus>>(*node_, dds::topics::service_status());
    frames_ = std::make_unique<dds::Reader<msg::RgbdFrame>>(*node_, dds::topics::rgbd_frames(), nullptr, 8);
    service_clients::ServiceTimeouts timeouts;
    timeouts.discovery_s = 10;
    timeouts.scene_reset_s = 120;
    timeouts.camera_move_s = 30;
    timeouts.grasp_execution_s = 120;
    timeouts.wait_while_busy = false;  // RequestWhileBusyIsRefused looks at the refusal itself
    arm_sim_ = std::make_unique<service_clients::ArmSimClient>(*node_, timeouts);
    // No settled-scene cache: these tests need resets that settle (the BUSY gate below); the cache
    // has its own test at the end.
    service_ = std::make_unique<testing::ServiceProcess>(AGDDS_BIN_ARM_SIM_SERVICE, "arm_sim", domain_.id(),
                                                         std::vector<std::string>{"--scene-cache-dir", "off"});
    std::string why;
    ASSERT_TRUE(service_->wait_ready(*status_, Millis(30000), &why)) << why;
    ASSERT_TRUE(frames_->wait_for_writers(1, Millis(10000)));
  }

  // Piles of 6 keep the suite quick on 2 cores; 10-object piles are measured by the benchmark.
  Expected<msg::SceneDescription> reset(uint32_t seed, uint32_t n = 6, int32_t target = -1,
                                        msg::SceneKind kind = msg::SCENE_PILE) {
    msg::SceneResetRequest r;
    r.episode_id("ep1");
    r.kind(kind);
    r.seed(seed);
    r.num_objects(n);
    r.target_object_id(target);
    return arm_sim_->reset_scene(r);
  }

  Expected<msg::CameraMoveReply> move(const geometry::Pose& pose, uint32_t view_id, const std::string& ep = "ep1") {
    msg::CameraMoveRequest r;
    r.episode_id(ep);
    r.view_id(view_id);
    r.target_camera_pose(msg_convert::to_msg(pose));
    r.capture(true);
    return arm_sim_->move_camera(r);
  }

  Expected<msg::GraspOutcome> execute(const std::vector<geometry::Pose>& candidates) {
    msg::GraspExecuteRequest r;
    r.episode_id("ep1");
    for (const auto& p : candidates) {
      msg::Grasp g;
      g.pose(msg_convert::to_msg(p));
      g.width_m(0.08);
      r.candidates().push_back(g);
    }
    return arm_sim_->execute_grasp(r);
  }

  // A top-down grasp (approach -z) through the middle of an upright object, closing along the
  // object's narrower horizontal axis.
  static geometry::Pose top_down_grasp(const msg::SceneObject& o) {
    const geometry::Pose X = msg_convert::to_pose(o.pose());
    const Eigen::Vector3d axis = o.extent_m().x() <= o.extent_m().y() ? X.linear().col(0) : X.linear().col(1);
    const Eigen::Vector3d x = Eigen::Vector3d(axis.x(), axis.y(), 0).normalized(), z(0, 0, -1);
    geometry::Pose g = geometry::Pose::Identity();
    g.linear().col(0) = x;
    g.linear().col(1) = z.cross(x);
    g.linear().col(2) = z;
    g.translation() = X.translation() + Eigen::Vector3d(0, 0, 0.5 * o.extent_m().z() + 0.005);
    return g;
  }

  static Eigen::Vector3d target_position(const msg::SceneDescription& d) {
    for (const auto& o : d.objects())
      if (o.object_id() == d.target_object_id()) return msg_convert::to_eigen(o.pose().position());
    return Eigen::Vector3d::Zero();
  }

  testing::DomainLease domain_;
  std::unique_ptr<dds::Node> node_;
  std::unique_ptr<dds::Reader<msg::ServiceStatus>> status_;
  std::unique_ptr<dds::Reader<msg::RgbdFrame>> frames_;
  std::unique_ptr<service_clients::ArmSimClient> arm_sim_;
  std::unique_ptr<testing::ServiceProcess> service_;
};

TEST_F(ArmSimContract, SeededPileSceneIsDeterministicAndViewsSeeTheTarget) {
  auto a = reset(5);
  ASSERT_TRUE(a.ok()) << a.failure().reason;
  EXPECT_GE(a->objects().size(), 5u);
  auto b = reset(5);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(a->scene_hash(), b->scene_hash()) << "same seed must give identical poses";
  auto c = reset(6);
  ASSERT_TRUE(c.ok());
  EXPECT_NE(a->scene_hash(), c->scene_hash());

  // Look at the target from 40 cm, 30 degrees off vertical.
  ASSERT_TRUE(reset(5).ok());
  const Eigen::Vector3d t = target_position(*a);
  const Eigen::Vector3d eye = t + 0.4 * Eigen::Vector3d(-std::sin(0.5), 0.0, std::cos(0.5));
  const geometry::Pose view = geometry::look_at(eye, t, Eigen::Vector3d::UnitX());
  auto m = move(view, 3);
  ASSERT_TRUE(m.ok()) << m.failure().reason;
  EXPECT_TRUE(m->reached());
  EXPECT_TRUE(m->frame_published());
  EXPECT_LT(m->position_error_m(), 1e-3);
  // The simulated arm moved there along a timed joint trajectory (half the URDF speed limits).
  EXPECT_GT(m->motion_time_s(), 0.2);
  EXPECT_LT((msg_convert::to_eigen(m->achieved_camera_pose().position()) - eye).norm(), 1e-3);

  auto f = frames_->wait_for([](const msg::RgbdFrame& fr) { return fr.view_id() == 3; }, Millis(10000));
  ASSERT_TRUE(f) << "no frame with view_id 3";
  EXPECT_EQ(f->source_request_id(), m->reply().request_id());
  EXPECT_EQ(f->episode_id(), "ep1");
  EXPECT_EQ(f->intrinsics().width(), 320u);
  EXPECT_EQ(f->intrinsics().height(), 240u);
  ASSERT_EQ(f->rgb().size(), 320u * 240 * 3);
  ASSERT_EQ(f->depth_m().size(), 320u * 240);
  size_t valid = 0, target = 0;
  for (size_t i = 0; i < f->depth_m().size(); ++i) {
    valid += f->depth_m()[i] > 0;
    target += f->target_mask()[i];
  }
  EXPECT_GT(valid, 0.9 * 320 * 240) << "looking down at a table, nearly every pixel has depth";
  EXPECT_GT(target, 50u) << "the target must be visible when the camera looks at it";
}

TEST_F(ArmSimContract, RefusesBadRequestsWithReasons) {
  // Before any scene.
  auto early = move(geometry::look_at({0.4, 0, 0.4}, {0.5, 0, 0}), 1);
  ASSERT_FALSE(early) << "expected a refusal";
  EXPECT_EQ(early.failure().status, msg::STATUS_FAILED_PRECONDITION);

  auto none = reset(1, 0);
  ASSERT_FALSE(none) << "expected a refusal";
  EXPECT_EQ(none.failure().status, msg::STATUS_INVALID_ARGUMENT);
  auto unknown_target = reset(1, 3, 99, msg::SCENE_PACKED);
  ASSERT_FALSE(unknown_target) << "expected a refusal";
  EXPECT_EQ(unknown_target.failure().status, msg::STATUS_NOT_FOUND);
  EXPECT_NE(unknown_target.failure().reason.find("99"), std::string::npos);

  ASSERT_TRUE(reset(2, 3, -1, msg::SCENE_PACKED).ok());
  msg::CameraMoveRequest nan_req;
  nan_req.episode_id("ep1");
  nan_req.target_camera_pose().orientation().w(NAN);
  auto nan = arm_sim_->move_camera(nan_req);
  ASSERT_FALSE(nan) << "expected a refusal";
  EXPECT_EQ(nan.failure().status, msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(nan.failure().reason.find("quaternion"), std::string::npos);

  auto wrong_episode = move(geometry::look_at({0.4, 0, 0.4}, {0.5, 0, 0}), 1, "ep-unknown");
  ASSERT_FALSE(wrong_episode) << "expected a refusal";
  EXPECT_EQ(wrong_episode.failure().status, msg::STATUS_NOT_FOUND);

  auto far = move(geometry::look_at({1.5, 0, 0.5}, {0.5, 0, 0}), 1);
  ASSERT_FALSE(far) << "expected a refusal";
  EXPECT_EQ(far.failure().status, msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(far.failure().reason.find("workspace"), std::string::npos);

  // Inside the workspace sphere but 0.98 m from the shoulder: beyond the arm's ~0.91 m reach.
  auto unreachable = move(geometry::look_at({0.95, 0.0, 0.1}, {0.95, 0.0, 0.0}, Eigen::Vector3d::UnitX()), 1);
  ASSERT_FALSE(unreachable) << "expected a refusal";
  EXPECT_EQ(unreachable.failure().status, msg::STATUS_UNREACHABLE);
  EXPECT_FALSE(unreachable.failure().reason.empty());

  // The service survived all of it.
  EXPECT_TRUE(move(geometry::look_at({0.35, 0, 0.45}, {0.5, 0, 0}, Eigen::Vector3d::UnitX()), 2).ok());
  EXPECT_TRUE(service_->child().running());
}

TEST_F(ArmSimContract, GraspOutcomesOnASingleObject) {
  // Find a seed whose single object is a box or cylinder narrow enough for the 8 cm stroke.
  std::optional<msg::SceneDescription> scene;
  for (uint32_t seed = 1; seed < 40 && !scene; ++seed) {
    auto r = reset(seed, 1, -1, msg::SCENE_SINGLE);
    ASSERT_TRUE(r.ok()) << r.failure().reason;
    const auto& o = r->objects()[0];
    const std::string f = o.shape_family().to_string();
    if ((f == "box" || f == "cylinder") && std::min(o.extent_m().x(), o.extent_m().y()) < 0.06 &&
        o.extent_m().z() > 0.03)
      scene = *r;
  }
  ASSERT_TRUE(scene) << "no single box/cylinder scene in seeds 1..39";
  const auto& object = scene->objects()[0];

  auto empty = execute({});
  ASSERT_TRUE(empty.ok()) << empty.failure().reason;
  EXPECT_EQ(empty->outcome(), msg::GRASP_INVALID);
  EXPECT_EQ(empty->executed_index(), -1);

  geometry::Pose far = top_down_grasp(object);
  far.translation() = Eigen::Vector3d(1.3, 0.0, 0.05);
  auto unreachable = execute({far});
  ASSERT_TRUE(unreachable.ok());
  EXPECT_EQ(unreachable->outcome(), msg::GRASP_INVALID);
  EXPECT_NE(unreachable->details().to_string().find("reachable"), std::string::npos);

  // The first candidate is unreachable, the second is the good one: the second runs.
  auto good = execute({far, top_down_grasp(object)});
  ASSERT_TRUE(good.ok()) << good.failure().reason;
  EXPECT_EQ(good->executed_index(), 1);
  EXPECT_EQ(good->outcome(), msg::GRASP_SUCCESS) << good->details() << " (" << object.shape_family() << ")";
  EXPECT_GT(good->final_width_m(), 0.01);
  EXPECT_GT(good->target_lift_m(), 0.05);
  EXPECT_EQ(good->lifted_object_id(), static_cast<int>(object.object_id()));
  EXPECT_TRUE(good->target_contact());
  // Executed by the whole arm: a simulated move to the pregrasp, then the grasp (1.3 s schedule).
  EXPECT_EQ(good->details().to_string().rfind("arm execution", 0), 0u) << good->details();
  EXPECT_GT(good->transit_time_s(), 0.2);
  EXPECT_NEAR(good->sim_time_s(), 1.3, 0.011);

  geometry::Pose beside = top_down_grasp(object);
  beside.translation() += Eigen::Vector3d(0.0, 0.15, 0.0);
  auto miss = execute({beside});
  ASSERT_TRUE(miss.ok()) << miss.failure().reason;
  EXPECT_EQ(miss->outcome(), msg::GRASP_FAIL) << miss->details();
  EXPECT_LT(miss->final_width_m(), 0.005);
  // No finger touched the target; the trial stopped once the fingers had closed on nothing.
  EXPECT_FALSE(miss->target_contact());
  EXPECT_LT(miss->sim_time_s(), 0.65);

  msg::GraspExecuteRequest nan_req;
  nan_req.episode_id("ep1");
  nan_req.candidates().resize(1);
  nan_req.candidates()[0].pose().position().x(NAN);
  auto nan = arm_sim_->execute_grasp(nan_req);
  ASSERT_FALSE(nan) << "expected a refusal";
  EXPECT_EQ(nan.failure().status, msg::STATUS_INVALID_ARGUMENT);

  // A predicted width pre-shapes the fingers (width + 2 cm); a negative one is refused.
  msg::GraspExecuteRequest sized;
  sized.episode_id("ep1");
  sized.candidates().resize(1);
  sized.candidates()[0].pose(msg_convert::to_msg(top_down_grasp(object)));
  sized.candidates()[0].width_m(std::min(object.extent_m().x(), object.extent_m().y()));
  auto preshaped = arm_sim_->execute_grasp(sized);
  ASSERT_TRUE(preshaped.ok()) << preshaped.failure().reason;
  EXPECT_EQ(preshaped->outcome(), msg::GRASP_SUCCESS) << preshaped->details();
  sized.candidates()[0].width_m(-0.01);
  auto negative = arm_sim_->execute_grasp(sized);
  ASSERT_FALSE(negative) << "expected a refusal";
  EXPECT_EQ(negative.failure().status, msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(negative.failure().reason.find("width_m"), std::string::npos);
}

// In clutter the trial simulates the target with its touching neighbours fixed (docs/arm_sim.md):
// seconds per grasp instead of minutes with every object free.
TEST_F(ArmSimContract, GraspInAPileRunsInSeconds) {
  auto r = reset(5);
  ASSERT_TRUE(r.ok()) << r.failure().reason;
  const msg::SceneDescription scene = *r;
  const msg::SceneObject* target = nullptr;
  for (const auto& o : scene.objects())
    if (o.object_id() == scene.target_object_id()) target = &o;
  ASSERT_NE(target, nullptr);
  // Top-down through the target's bounds centre (it may lie tumbled in the pile).
  geometry::Pose grasp = top_down_grasp(*target);
  grasp.translation() = msg_convert::to_pose(target->pose()) * Eigen::Vector3d(0, 0, 0.5 * target->extent_m().z());
  auto at_target = execute({grasp});
  ASSERT_TRUE(at_target.ok()) << at_target.failure().reason;
  EXPECT_EQ(at_target->executed_index(), 0);
  const auto outcome = at_target->outcome();
  EXPECT_TRUE(outcome == msg::GRASP_SUCCESS || outcome == msg::GRASP_DROP || outcome == msg::GRASP_FAIL)
      << at_target->details();
  EXPECT_GT(at_target->sim_time_s(), 0.3);
  EXPECT_LT(at_target->wall_time_s(), 45.0) << at_target->details();
  std::printf("pile grasp at the target (%s): outcome %d, %.2f s wall, %s\n", target->shape_family().c_str(),
              static_cast<int>(outcome), at_target->wall_time_s(), at_target->details().c_str());

  // 25 cm beside the pile, over bare table: Fail, and nothing of the pile moved into the fingers.
  geometry::Pose beside = grasp;
  beside.translation() = Eigen::Vector3d(0.5, 0.3, 0.025);
  auto miss = execute({beside});
  ASSERT_TRUE(miss.ok()) << miss.failure().reason;
  EXPECT_EQ(miss->outcome(), msg::GRASP_FAIL) << miss->details();
  EXPECT_FALSE(miss->target_contact());
}

TEST_F(ArmSimContract, GraspBeforeAnySceneIsRefused) {
  auto r = execute({geometry::Pose::Identity()});
  ASSERT_FALSE(r) << "expected a refusal";
  EXPECT_EQ(r.failure().status, msg::STATUS_FAILED_PRECONDITION);
}

TEST_F(ArmSimContract, RequestWhileBusyIsRefused) {
  auto slow = std::async(std::launch::async, [&] { return reset(11); });
  // The gate: the service says BUSY once the reset (settling a pile: seconds) is running.
  const auto busy = status_->wait_for([](const msg::ServiceStatus& s) { return s.state() == msg::SERVICE_BUSY; },
                                      Millis(30000));
  ASSERT_TRUE(busy) << "no BUSY status while the reset runs";
  auto second = move(geometry::look_at({0.4, 0, 0.4}, {0.5, 0, 0}), 1);
  ASSERT_FALSE(second) << "expected a refusal";
  EXPECT_EQ(second.failure().status, msg::STATUS_BUSY);
  EXPECT_TRUE(slow.get().ok());
}

// The orchestrator's clients wait while a service is busy (an earlier request still runs, say
// one whose reply it gave up on) and send again, within the call's timeout.
TEST_F(ArmSimContract, AClientThatWaitsWhileBusyIsServedOnceTheServiceIsFree) {
  service_clients::ServiceTimeouts waiting;
  waiting.discovery_s = 10;
  waiting.camera_move_s = 120;
  ASSERT_TRUE(waiting.wait_while_busy);
  service_clients::ArmSimClient patient(*node_, waiting);
  auto slow = std::async(std::launch::async, [&] { return reset(12); });
  const auto busy = status_->wait_for([](const msg::ServiceStatus& s) { return s.state() == msg::SERVICE_BUSY; },
                                      Millis(30000));
  ASSERT_TRUE(busy) << "no BUSY status while the reset runs";
  msg::CameraMoveRequest r;
  r.episode_id("ep1");
  r.view_id(1);
  r.target_camera_pose(msg_convert::to_msg(geometry::look_at({0.4, 0, 0.4}, {0.5, 0, 0})));
  r.capture(false);
  const auto moved = patient.move_camera(r);
  ASSERT_TRUE(moved) << moved.failure().reason << "\n" << service_->log_tail();
  EXPECT_TRUE(moved->reached());
  ASSERT_TRUE(slow.get().ok());
}

// Settled scenes persist across processes: a second arm_sim resets the seed from the cache folder
// (no settling, the same poses bit for bit), and a damaged entry is reported, settled again and
// rewritten, never trusted.
TEST_F(ArmSimContract, ASecondProcessTakesTheSettledSceneFromTheCacheAndADamagedEntryIsSettledAgain) {
  const std::string cache = testing::make_temp_dir("scene_cache");
  auto restart = [&] {
    EXPECT_EQ(service_->stop(), 0) << service_->log_tail();
    service_ = std::make_unique<testing::ServiceProcess>(AGDDS_BIN_ARM_SIM_SERVICE, "arm_sim", domain_.id(),
                                                         std::vector<std::string>{"--scene-cache-dir", cache});
    std::string why;
    ASSERT_TRUE(service_->wait_ready(*status_, Millis(30000), &why)) << why;
  };
  restart();
  const auto settled = reset(21);
  ASSERT_TRUE(settled) << settled.failure().reason;
  EXPECT_NE(service_->log_tail().find("(settled)"), std::string::npos) << service_->log_tail();
  std::vector<std::string> entries;
  for (const auto& e : std::filesystem::directory_iterator(cache)) entries.push_back(e.path().string());
  ASSERT_EQ(entries.size(), 1u) << "one file per settled scene";
  EXPECT_NE(entries[0].find("pile-seed21-"), std::string::npos) << entries[0];

  restart();
  const auto cached = reset(21);
  ASSERT_TRUE(cached) << cached.failure().reason;
  EXPECT_NE(service_->log_tail().find("(settled-scene cache)"), std::string::npos) << service_->log_tail();
  EXPECT_EQ(cached->scene_hash(), settled->scene_hash());
  EXPECT_EQ(cached->target_object_id(), settled->target_object_id());
  ASSERT_EQ(cached->objects().size(), settled->objects().size());
  for (size_t i = 0; i < cached->objects().size(); ++i) {
    EXPECT_EQ(cached->objects()[i].object_id(), settled->objects()[i].object_id());
    EXPECT_EQ(msg_convert::to_pose(cached->objects()[i].pose()).matrix(),
              msg_convert::to_pose(settled->objects()[i].pose()).matrix());
  }

  std::ofstream(entries[0]) << "{\"format\": \"agdds.settled_scene.v1\", \"objects\": [";
  restart();
  const auto resettled = reset(21);
  ASSERT_TRUE(resettled) << resettled.failure().reason;
  EXPECT_NE(service_->log_tail().find("settled-scene cache: ignored " + entries[0]), std::string::npos)
      << service_->log_tail();
  EXPECT_NE(service_->log_tail().find("(settled)"), std::string::npos) << service_->log_tail();
  EXPECT_EQ(resettled->scene_hash(), settled->scene_hash());
  std::ifstream rewritten(entries[0]);
  const std::string text((std::istreambuf_iterator<char>(rewritten)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"pose_hash\""), std::string::npos) << "the entry is rewritten whole:\n" << text;
}

}  // namespace
}  // namespace agdds
