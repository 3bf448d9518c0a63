// Request/reply semantics in one process (transport-free; the contract tests cover processes):
// correlation, BUSY when the executor is full, handler exceptions as INTERNAL, timeouts.
#include <gtest/gtest.h>

#include <future>
#include <set>

#include "agdds/dds/request_reply.hpp"
#include "agdds/dds/status_publisher.hpp"

namespace agdds::dds {
namespace {

using Req = msg::ServiceCommandRequest;
using Rep = msg::ServiceCommandReply;

Req named(const std::string& name) {
  Req r;
  r.service_name(name);
  return r;
}

TEST(RequestReply, RepliesEchoIdsAndCarryTheHandlersPayload) {
  Node node("rr_test");
  Server<Req, Rep> server(node, topics::service_command_request(), topics::service_command_reply(),
                          [](const Req& r) -> std::optional<Rep> {
                            Rep rep;
                            rep.info("hello " + r.service_name().to_string());
                            return rep;
                          });
  Client<Req, Rep> client(node, topics::service_command_request(), topics::service_command_reply());
  ASSERT_TRUE(client.wait_for_server(Millis(5000)));
  std::set<uint64_t> ids;
  for (int i = 0; i < 3; ++i) {
    auto r = client.call(named("n" + std::to_string(i)), Millis(3000));
    ASSERT_TRUE(r.ok()) << r.error;
    ids.insert(r.reply->reply().request_id());
    EXPECT_EQ(r.reply->reply().client_id(), node.client_id());
    EXPECT_EQ(r.reply->info(), "hello n" + std::to_string(i));
  }
  EXPECT_EQ(ids.size(), 3u) << "each call has its own request id";
  // A client made later on the same node (the same client_id) draws fresh ids: the server keeps
  // its last replies for late readers, and one of them must never pass for the new client's reply.
  Client<Req, Rep> later(node, topics::service_command_request(), topics::service_command_reply());
  ASSERT_TRUE(later.wait_for_server(Millis(5000)));
  auto r = later.call(named("later"), Millis(3000));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.reply->info(), "hello later");
  EXPECT_EQ(ids.count(r.reply->reply().request_id()), 0u) << "request id " << r.reply->reply().request_id() << " reused";
}

// The first request waits until the writer's match is Node::match_settle() old (the server may
// not have matched the client back yet: node.hpp); once it is, a client goes on at once.
TEST(RequestReply, AFreshClientWaitsForItsMatchToSettleOnlyOnce) {
  Node node("rr_settle");
  Server<Req, Rep> server(node, topics::service_command_request(), topics::service_command_reply(),
                          [](const Req&) -> std::optional<Rep> { return Rep(); });
  Client<Req, Rep> client(node, topics::service_command_request(), topics::service_command_reply());
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(client.wait_for_server(Millis(5000)));
  const auto first = std::chrono::steady_clock::now() - t0;
  EXPECT_GE(first, node.match_settle());
  const auto t1 = std::chrono::steady_clock::now();
  ASSERT_TRUE(client.wait_for_server(Millis(5000)));
  EXPECT_LT(std::chrono::steady_clock::now() - t1, node.match_settle() / 2) << "an old match does not wait again";
  EXPECT_TRUE(client.call(named("x"), Millis(3000)).ok());
}

TEST(RequestReply, FullExecutorAnswersBusyAndStatusCountsIt) {
  Node node("rr_busy");
  StatusPublisher status(node, "rr_busy", Millis(10000));
  SerialExecutor executor(0);
  std::promise<void> release;
  auto gate = release.get_future().share();
  Server<Req, Rep> server(
      node, topics::service_command_request(), topics::service_command_reply(),
      [gate](const Req&) -> std::optional<Rep> {
        gate.wait();
        return Rep();
      },
      &executor, &status);
  Client<Req, Rep> client(node, topics::service_command_request(), topics::service_command_reply());
  ASSERT_TRUE(client.wait_for_server(Millis(5000)));
  auto slow = std::async(std::launch::async, [&] { return client.call(named("slow"), Millis(10000)); });
  ASSERT_TRUE(poll_until([&] { return executor.busy(); }, Millis(5000)));
  EXPECT_EQ(status.state(), msg::SERVICE_BUSY);
  auto busy = client.call(named("second"), Millis(3000));
  ASSERT_TRUE(busy) << busy.error;
  EXPECT_EQ(busy.reply->reply().status(), msg::STATUS_BUSY);
  EXPECT_FALSE(busy.reply->reply().reason().to_string().empty());
  release.set_value();
  auto first = slow.get();
  EXPECT_TRUE(first.ok()) << first.error;
  EXPECT_TRUE(poll_until([&] { return status.state() == msg::SERVICE_READY; }, Millis(2000)));
  const auto snap = status.snapshot();
  EXPECT_EQ(snap.requests_served(), 1u);
  EXPECT_EQ(snap.requests_rejected(), 1u);
  EXPECT_NE(snap.last_error().to_string().find("BUSY"), std::string::npos);
}

TEST(RequestReply, HandlerExceptionBecomesInternalErrorAndServerKeepsServing) {
  Node node("rr_throw");
  Server<Req, Rep> server(node, topics::service_command_request(), topics::service_command_reply(),
                          [](const Req& r) -> std::optional<Rep> {
                            if (r.service_name() == "bad") throw std::runtime_error("kaputt");
                            return Rep();
                          });
  Client<Req, Rep> client(node, topics::service_command_request(), topics::service_command_reply());
  ASSERT_TRUE(client.wait_for_server(Millis(5000)));
  auto r = client.call(named("bad"), Millis(3000));
  ASSERT_TRUE(r) << r.error;
  EXPECT_EQ(r.reply->reply().status(), msg::STATUS_INTERNAL);
  EXPECT_NE(r.reply->reply().reason().to_string().find("kaputt"), std::string::npos);
  EXPECT_TRUE(client.call(named("good"), Millis(3000)).ok());
}

TEST(RequestReply, NoServerMeansATimeoutWithTheReason) {
  Node node("rr_alone");
  Client<Req, Rep> client(node, topics::service_command_request(), topics::service_command_reply());
  EXPECT_FALSE(client.wait_for_server(Millis(300)));
  auto r = client.call(named("x"), Millis(300));
  EXPECT_FALSE(r);
  EXPECT_NE(r.error.find("no server matched"), std::string::npos) << r.error;
}

TEST(RequestReply, RequestsWithoutClientIdAreDroppedNotAnswered) {
  Node node("rr_anon");
  std::atomic<int> handled{0};
  Server<Req, Rep> server(node, topics::service_command_request(), topics::service_command_reply(),
                          [&](const Req&) -> std::optional<Rep> {
                            ++handled;
                            return Rep();
                          });
  Writer<Req> raw(node, topics::service_command_request());
  Reader<Rep> replies(node, topics::service_command_reply());
  ASSERT_TRUE(raw.wait_for_readers(1, Millis(5000)));
  raw.write(named("anonymous"));
  EXPECT_FALSE(replies.take(Millis(500)));
  EXPECT_EQ(handled, 0);
}

}  // namespace
}  // namespace agdds::dds
