// The service kit (ServiceRuntime) in one process: serve() turns a Failure into a reply with its
// status and reason and an exception into one INTERNAL reply; DESCRIBE merges the service's fields
// into the base ones; a worker job makes the service BUSY; STOPPING is final; heard_services
// lists a live status publisher once, and no longer once it is gone.
#include <gtest/gtest.h>

#include <unistd.h>

#include <future>
#include <nlohmann/json.hpp>

#include "agdds/dds/service_runtime.hpp"

namespace agdds::dds {
namespace {

using Req = msg::SceneResetRequest;
using Rep = msg::SceneDescription;

class ServiceKit : public ::testing::Test {
 protected:
  ServiceRuntime runtime_{"kit_test", DdsOptions{}};
  Node client_node_{"kit_client"};
  Client<Req, Rep> client_{client_node_, topics::scene_reset_request(), topics::scene_reset_reply()};

  CallResult<Rep> call(const std::string& episode) {
    Req r;
    r.episode_id(episode);
    return client_.call(r, Millis(5000));
  }
};

TEST_F(ServiceKit, GivenAHandlerThenValuesFailuresAndExceptionsBecomeReplies) {
  runtime_.serve<Req, Rep>(topics::scene_reset_request(), topics::scene_reset_reply(),
                           [](const Req& r) -> Expected<Rep> {
                             const std::string ep = r.episode_id().to_string();
                             if (ep == "missing") return Failure::not_found("unknown episode '" + ep + "'");
                             if (ep == "bug") throw std::logic_error("an invariant broke");
                             Rep rep;
                             rep.episode_id(ep);
                             return rep;
                           });
  ASSERT_TRUE(client_.wait_for_server(Millis(5000)));
  auto ok = call("ep1");
  ASSERT_TRUE(ok.ok()) << ok.error;
  EXPECT_EQ(ok.reply->episode_id(), "ep1");
  EXPECT_EQ(ok.reply->reply().client_id(), client_node_.client_id());

  auto missing = call("missing");
  ASSERT_TRUE(missing) << missing.error;
  EXPECT_EQ(missing.reply->reply().status(), msg::STATUS_NOT_FOUND);
  EXPECT_EQ(missing.reply->reply().reason(), "unknown episode 'missing'");

  auto bug = call("bug");
  ASSERT_TRUE(bug) << bug.error;
  EXPECT_EQ(bug.reply->reply().status(), msg::STATUS_INTERNAL);
  EXPECT_EQ(bug.reply->reply().reason(), "internal error: an invariant broke");
}

TEST_F(ServiceKit, GivenARequestWhileAnotherRunsThenBusyAtOnce) {
  std::promise<void> entered, release;
  auto gate = release.get_future().share();
  runtime_.serve<Req, Rep>(topics::scene_reset_request(), topics::scene_reset_reply(),
                           [&, gate](const Req& r) -> Expected<Rep> {
                             if (r.episode_id() == "slow") {
                               entered.set_value();
                               gate.wait();
                             }
                             return Rep();
                           });
  ASSERT_TRUE(client_.wait_for_server(Millis(5000)));
  auto slow = std::async(std::launch::async, [&] { return call("slow"); });
  entered.get_future().wait();  // the gate: the slow request is running now
  EXPECT_EQ(runtime_.state(), msg::SERVICE_BUSY);
  auto second = call("fast");
  ASSERT_TRUE(second) << second.error;
  EXPECT_EQ(second.reply->reply().status(), msg::STATUS_BUSY);
  release.set_value();
  EXPECT_TRUE(slow.get().ok());
}

TEST_F(ServiceKit, DescribeMergesTheServiceFieldsIntoTheBaseOnes) {
  runtime_.describe_with([] { return nlohmann::json{{"episode_id", "ep7"}, {"dof", 9}}; });
  const auto j = nlohmann::json::parse(runtime_.describe());
  EXPECT_EQ(j.at("service"), "kit_test");
  EXPECT_EQ(j.at("pid").get<int>(), static_cast<int>(getpid()));
  EXPECT_TRUE(j.contains("domain_id"));
  EXPECT_NE(j.at("dds_profile").get<std::string>().find("loopback"), std::string::npos);
  EXPECT_EQ(j.at("episode_id"), "ep7");
  EXPECT_EQ(j.at("dof"), 9);
}

TEST_F(ServiceKit, GivenAWorkerJobThenTheServiceIsBusyUntilItEnds) {
  std::promise<void> entered, release;
  auto gate = release.get_future().share();
  auto& worker = runtime_.start_worker<int>([&, gate](const int&, const std::atomic<bool>&) {
    entered.set_value();
    gate.wait();
  });
  worker.submit(1);
  entered.get_future().wait();
  EXPECT_EQ(runtime_.state(), msg::SERVICE_BUSY);
  release.set_value();
  worker.wait_idle();
  EXPECT_TRUE(poll_until([&] { return runtime_.state() == msg::SERVICE_READY; }, Millis(2000)));
}

TEST(StatusPublisher, GivenStoppingThenWorkEndingAfterwardsDoesNotMakeTheServiceReadyAgain) {
  Node node("stopping_test");
  StatusPublisher status(node, "stopping_test", Millis(10000));
  status.set_state(msg::SERVICE_READY);
  status.on_work_started();
  EXPECT_EQ(status.state(), msg::SERVICE_BUSY);
  status.set_state(msg::SERVICE_STOPPING);  // shutdown arrives during a training run
  status.on_work_finished();
  EXPECT_EQ(status.state(), msg::SERVICE_STOPPING);
  status.set_state(msg::SERVICE_READY);
  EXPECT_EQ(status.state(), msg::SERVICE_STOPPING);
}

TEST(HeardServices, GivenALiveStatusPublisherThenItIsHeardOnceAndNotAfterItIsGone) {
  Node listener("heard_listener");
  {
    Node node("heard_service");
    StatusPublisher status(node, "heard_svc", Millis(1000));
    status.set_state(msg::SERVICE_READY);
    const auto heard = heard_services(listener, Millis(1500));
    ASSERT_EQ(heard.size(), 1u);
    EXPECT_EQ(heard[0].service_name(), "heard_svc");
    EXPECT_EQ(heard[0].instance_id(), status.instance_id());
    EXPECT_EQ(heard[0].state(), msg::SERVICE_READY) << "the latest state, not the first heartbeat's STARTING";
    EXPECT_EQ(heard[0].pid(), static_cast<uint32_t>(::getpid()));
  }
  // Its writer is gone, so a new reader gets no history of it (transient local needs a live writer).
  EXPECT_TRUE(heard_services(listener, Millis(1000)).empty());
}

}  // namespace
}  // namespace agdds::dds
