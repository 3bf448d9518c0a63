// Contract of mapping_service as a real process. The test plays arm_sim's part on DDS: it describes
// a seeded packed scene (as a scene-reset reply) and publishes frames rendered by the arm_sim
// library, converted by the same code arm_sim_service uses. It checks the frame statuses (accepted,
// or rejected with the reason, map unchanged), the progress stream, map versions with their H_D,
// the held-out PSNR of the published map, episode changes, and the exported picture.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "agdds/arm_sim/scene_generation.hpp"
#include "agdds/arm_sim/scene_rendering.hpp"
#include "agdds/dds/io.hpp"
#include "agdds/dds/time.hpp"
#include "agdds/mapping/map_trainer.hpp"
#include "agdds/msg_convert/convert.hpp"
#include "agdds/msg_convert/frame_convert.hpp"
#include "agdds/msg_convert/map_convert.hpp"
#include "agdds/splat/ply_io.hpp"
#include "agdds/testing/contract_harness.hpp"
#include "agdds/views/candidate_views.hpp"

namespace agdds {
namespace {

using dds::Millis;
constexpr int kSteps = 200;

class MappingContract : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    arm_sim::SceneOptions o;
    o.object_count = 5;
    scene_ = new arm_sim::Scene(arm_sim::generate_packed_scene(11, o));
  }
  static void TearDownTestSuite() { delete scene_; }

  void SetUp() override {
    dds::DdsOptions o;
    o.domain_id = domain_.id();
    node_ = std::make_unique<dds::Node>("mapping_contract", o);
    status_ = std::make_unique<dds::Reader<msg::ServiceStatus>>(*node_, dds::topics::service_status());
    scenes_ = std::make_unique<dds::Writer<msg::SceneDescription>>(*node_, dds::topics::episode_scene());
    frames_ = std::make_unique<dds::Writer<msg::RgbdFrame>>(*node_, dds::topics::rgbd_frames());
    frame_status_ = std::make_unique<dds::Reader<msg::FrameStatus>>(*node_, dds::topics::frame_status(), nullptr, 1024);
    progress_ = std::make_unique<dds::Reader<msg::MappingProgress>>(*node_, dds::topics::mapping_progress(), nullptr, 4096);
    maps_ = std::make_unique<dds::Reader<msg::GaussianMap>>(*node_, dds::topics::gaussian_map(), nullptr, 16);
    fisher_ = std::make_unique<dds::Reader<msg::FisherDiagonal>>(*node_, dds::topics::fisher_diagonal(), nullptr, 16);
    export_dir_ = testing::make_temp_dir("contract_mapping");
    service_ = std::make_unique<testing::ServiceProcess>(
        AGDDS_BIN_MAPPING_SERVICE, "mapping", domain_.id(),
        std::vector<std::string>{"--steps-per-view", std::to_string(kSteps), "--progress-every", "50", "--export-dir",
                                 export_dir_});
    std::string why;
    ASSERT_TRUE(service_->wait_ready(*status_, Millis(30000), &why)) << why;
    ASSERT_TRUE(frames_->wait_for_readers(1, Millis(10000)));
    ASSERT_TRUE(scenes_->wait_for_readers(1, Millis(10000)));
    ASSERT_TRUE(frame_status_->wait_for_writers(1, Millis(10000)));
    ASSERT_TRUE(maps_->wait_for_writers(1, Millis(10000)));
  }

  void TearDown() override {
    if (service_) {
      EXPECT_EQ(service_->stop(), 0) << service_->log_tail();
    }
  }

  void describe_scene(const std::string& episode, std::uint64_t request_id) {
    msg::SceneDescription d;
    d.reply().client_id("contract_mapping");
    d.reply().request_id(request_id);
    d.reply().status(msg::STATUS_OK);
    d.episode_id(episode);
    d.kind(msg::SCENE_PACKED);
    d.seed(11);
    d.target_object_id(static_cast<std::uint32_t>(scene_->target_id));
    ASSERT_TRUE(scenes_->write(d));
  }

  Eigen::Vector3d target() const { return scene_->object(scene_->target_id).world_T_object.translation(); }

  msg::RgbdFrame render(const geometry::Pose& pose, const std::string& episode, std::uint32_t view_id) const {
    const camera::PinholeCamera cam = camera::PinholeCamera::from_horizontal_fov(192, 144, M_PI / 2);
    msg::RgbdFrame m = msg_convert::to_frame_msg(arm_sim::render_scene(*scene_, cam, pose), cam, pose);
    m.episode_id(episode);
    m.view_id(view_id);
    return m;
  }
  msg::RgbdFrame view(int k, const std::string& episode, std::uint32_t view_id) const {
    const double az[4] = {M_PI / 2, 3 * M_PI / 2, M_PI, 1.25 * M_PI};
    return render(views::sphere_view(target(), 0.40, 35 * M_PI / 180, az[k]), episode, view_id);
  }

  // The FrameStatus for (episode, view_id) published after this call.
  msg::FrameStatus send_and_status(const msg::RgbdFrame& f) {
    EXPECT_TRUE(frames_->write(f));
    auto st = frame_status_->wait_for(
        [&](const msg::FrameStatus& s) {
          return s.view_id() == f.view_id() && s.episode_id().to_string() == f.episode_id().to_string();
        },
        Millis(10000));
    EXPECT_TRUE(st.has_value()) << "no FrameStatus for view " << f.view_id() << "\n" << service_->log_tail();
    return st.value_or(msg::FrameStatus{});
  }

  std::optional<msg::GaussianMap> wait_map(const std::string& episode, std::uint64_t version) {
    return maps_->wait_for(
        [&](const msg::GaussianMap& m) { return m.episode_id().to_string() == episode && m.map_version() == version; },
        Millis(120000));
  }

  static inline arm_sim::Scene* scene_ = nullptr;
  testing::DomainLease domain_;
  std::unique_ptr<dds::Node> node_;
  std::unique_ptr<dds::Reader<msg::ServiceStatus>> status_;
  std::unique_ptr<dds::Writer<msg::SceneDescription>> scenes_;
  std::unique_ptr<dds::Writer<msg::RgbdFrame>> frames_;
  std::unique_ptr<dds::Reader<msg::FrameStatus>> frame_status_;
  std::unique_ptr<dds::Reader<msg::MappingProgress>> progress_;
  std::unique_ptr<dds::Reader<msg::GaussianMap>> maps_;
  std::unique_ptr<dds::Reader<msg::FisherDiagonal>> fisher_;
  std::string export_dir_;
  std::unique_ptr<testing::ServiceProcess> service_;
};

TEST_F(MappingContract, BadFramesAreRejectedWithTheReasonAndNoMapIsMade) {
  // Before any scene.
  auto st = send_and_status(view(0, "ep1", 0));
  EXPECT_FALSE(st.accepted());
  EXPECT_NE(st.reason().to_string().find("no scene yet"), std::string::npos) << st.reason().to_string();

  describe_scene("ep1", 1);
  ASSERT_TRUE(dds::poll_until([&] { return send_and_status(view(0, "other", 0)).reason().to_string().find("unknown episode 'other'") != std::string::npos; }, Millis(5000)));

  msg::RgbdFrame short_rgb = view(0, "ep1", 1);
  short_rgb.rgb().resize(short_rgb.rgb().size() - 3);
  st = send_and_status(short_rgb);
  EXPECT_FALSE(st.accepted());
  EXPECT_NE(st.reason().to_string().find("rgb has"), std::string::npos) << st.reason().to_string();

  msg::RgbdFrame nan_depth = view(0, "ep1", 2);
  nan_depth.depth_m()[100] = std::numeric_limits<float>::quiet_NaN();
  st = send_and_status(nan_depth);
  EXPECT_FALSE(st.accepted());
  EXPECT_NE(st.reason().to_string().find("depth_m[100]"), std::string::npos) << st.reason().to_string();

  msg::RgbdFrame nan_pose = view(0, "ep1", 3);
  nan_pose.camera_pose().position().x(std::numeric_limits<double>::quiet_NaN());
  st = send_and_status(nan_pose);
  EXPECT_FALSE(st.accepted());
  EXPECT_NE(st.reason().to_string().find("camera_pose position is not finite"), std::string::npos) << st.reason().to_string();

  msg::RgbdFrame zero_k = view(0, "ep1", 4);
  zero_k.intrinsics().fx(0.0);
  st = send_and_status(zero_k);
  EXPECT_FALSE(st.accepted());
  EXPECT_NE(st.reason().to_string().find("intrinsics"), std::string::npos) << st.reason().to_string();

  // One good view is accepted but (min_views 2) trains nothing; a repeat of its id is refused.
  st = send_and_status(view(0, "ep1", 5));
  EXPECT_TRUE(st.accepted()) << st.reason().to_string();
  st = send_and_status(view(1, "ep1", 5));
  EXPECT_FALSE(st.accepted());
  EXPECT_NE(st.reason().to_string().find("already received"), std::string::npos) << st.reason().to_string();
  std::this_thread::sleep_for(Millis(500));
  EXPECT_TRUE(maps_->take_all().empty()) << "no map may come from one view and rejected frames";
  // The service is alive and tells why the last frame failed.
  const auto alive = service_->wait_ready(*status_, Millis(5000));
  ASSERT_TRUE(alive.has_value());
}

TEST_F(MappingContract, ViewsGiveVersionedMapsWithFisherAndAHeldOutPsnrFloor) {
  describe_scene("ep1", 1);
  ASSERT_TRUE(dds::poll_until([&] { return send_and_status(view(0, "ep1", 10)).accepted(); }, Millis(5000)));
  EXPECT_TRUE(send_and_status(view(1, "ep1", 11)).accepted());

  auto m1 = wait_map("ep1", 1);
  ASSERT_TRUE(m1.has_value()) << service_->log_tail();
  EXPECT_EQ(m1->view_ids(), (std::vector<std::uint32_t>{10, 11}));
  EXPECT_EQ(m1->training_steps(), static_cast<std::uint32_t>(kSteps));
  EXPECT_GT(m1->num_gaussians(), 500u);
  EXPECT_EQ(msg_convert::validate_gaussian_map(*m1), "");
  auto f1 = fisher_->wait_for([](const msg::FisherDiagonal& f) { return f.map_version() == 1; }, Millis(5000));
  ASSERT_TRUE(f1.has_value());
  ASSERT_EQ(f1->h_means().size(), 3u * m1->num_gaussians());
  EXPECT_EQ(f1->view_ids(), m1->view_ids());
  double h_sum = 0;
  for (float h : f1->h_means()) {
    ASSERT_TRUE(std::isfinite(h) && h >= 0.f);
    h_sum += h;
  }
  EXPECT_GT(h_sum, 0.0);

  // Progress: steps 50..200 of version 1, increasing, finite loss.
  std::vector<msg::MappingProgress> p;
  for (auto& s : progress_->take_all())
    if (s.map_version() == 1) p.push_back(s);
  ASSERT_EQ(p.size(), static_cast<std::size_t>(kSteps / 50));
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p[i].step(), 50u * (i + 1));
    EXPECT_EQ(p[i].total_steps(), static_cast<std::uint32_t>(kSteps));
    EXPECT_TRUE(std::isfinite(p[i].loss()));
  }

  // The published map renders a view it was never trained on close to the camera image.
  const geometry::Pose held_out_pose = views::sphere_view(target(), 0.42, 40 * M_PI / 180, 1.0 * M_PI);
  const auto held = msg_convert::to_training_frame(render(held_out_pose, "ep1", 99));
  ASSERT_TRUE(held) << held.failure().reason;
  const frames::TrainingFrame& h = *held;
  splat::SplatRenderer renderer(splat::RenderSettings{1});
  splat::RenderImages img;
  renderer.render(msg_convert::to_splat_map(*m1), h.camera, h.world_T_camera, img);
  const double psnr = mapping::rgb_psnr(img.rgb, h.rgb);
  EXPECT_GT(psnr, 22.0) << "held-out PSNR of map v1";
  std::printf("held-out PSNR of map v1 (2 views, %d steps): %.2f dB\n", kSteps, psnr);

  // A third view: version 2 over three views; a view sent during training waits for the next run.
  EXPECT_TRUE(send_and_status(view(2, "ep1", 12)).accepted());
  auto m2 = wait_map("ep1", 2);
  ASSERT_TRUE(m2.has_value()) << service_->log_tail();
  EXPECT_EQ(m2->view_ids(), (std::vector<std::uint32_t>{10, 11, 12}));
  EXPECT_EQ(m2->training_steps(), 2u * kSteps);
  renderer.render(msg_convert::to_splat_map(*m2), h.camera, h.world_T_camera, img);
  const double psnr2 = mapping::rgb_psnr(img.rgb, h.rgb);
  EXPECT_GT(psnr2, psnr - 1.0) << "a third view must not make the held-out view worse";
  std::printf("held-out PSNR of map v2 (3 views): %.2f dB\n", psnr2);
  EXPECT_TRUE(std::filesystem::exists(export_dir_ + "/ep1_map_v1.png"));
  EXPECT_TRUE(std::filesystem::exists(export_dir_ + "/ep1_map_v2.png"));
  // The exported .ply holds exactly the published map.
  const splat::GaussianMap ply = splat::read_3dgs_ply(export_dir_ + "/ep1_map_v2.ply");
  const splat::GaussianMap published = msg_convert::to_splat_map(*m2);
  ASSERT_EQ(ply.size(), published.size());
  EXPECT_EQ(ply.means, published.means);
  EXPECT_EQ(ply.colors, published.colors);
  EXPECT_EQ(ply.target_logits, published.target_logits);

  // A new scene starts a new episode: frames of the old one are refused, the new one maps anew.
  describe_scene("ep2", 2);
  ASSERT_TRUE(dds::poll_until(
      [&] {
        return send_and_status(view(3, "ep1", 13)).reason().to_string().find("unknown episode 'ep1'") != std::string::npos;
      },
      Millis(5000)));
  EXPECT_TRUE(send_and_status(view(0, "ep2", 0)).accepted());
  EXPECT_TRUE(send_and_status(view(1, "ep2", 1)).accepted());
  auto e2 = wait_map("ep2", 1);
  ASSERT_TRUE(e2.has_value()) << service_->log_tail();
  EXPECT_EQ(e2->view_ids(), (std::vector<std::uint32_t>{0, 1}));
  EXPECT_EQ(e2->training_steps(), static_cast<std::uint32_t>(kSteps));
}

}  // namespace
}  // namespace agdds
