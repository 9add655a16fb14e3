// What a request asks, decided without sockets (src/serve/api_request.h): the token's sources and
// their order, routes with queries and percent-encoding, and bodies to commands.
#include "serve/api_request.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace fido::serve {
namespace {

RequestHead get(std::string_view target, std::string_view authorization = {},
                std::string_view cookie = {}) {
  return {"GET", target, authorization, cookie};
}

TEST(ApiRequest, TheTokenComesFromTheHeaderThenTheQueryThenTheCookie) {
  EXPECT_EQ(presented_token(get("/?token=q", "Bearer h", "fido_token=c")), "h");
  EXPECT_EQ(presented_token(get("/?a=1&token=q&token=r", "Basic x", "fido_token=c")), "q");
  EXPECT_EQ(presented_token(get("/api/status", "", "a=1; fido_token=c; b=2")), "c");
  EXPECT_EQ(presented_token(get("/api/status?token=a%2Db+c")), "a-b c");
  EXPECT_EQ(presented_token(get("/api/status", "", "my_fido_token=c; fido_tokens=d")), "");
  EXPECT_EQ(presented_token(get("/api/status")), "");
}

TEST(ApiRequest, RoutesIgnoreTheQueryAndDecodeThePath) {
  EXPECT_EQ(route(get("/api/st%61tus?token=x")).kind, Route::Kind::status);
  EXPECT_EQ(route({"HEAD", "/api/world", {}, {}}).kind, Route::Kind::world);
  EXPECT_EQ(route(get("/api/events")).kind, Route::Kind::events);
  const Route page = route(get("/?token=x"));
  ASSERT_EQ(page.kind, Route::Kind::asset);
  EXPECT_EQ(page.asset->name, "index.html");
  EXPECT_EQ(route(get("/index.html")).kind, Route::Kind::not_found);
  EXPECT_EQ(route(get("/api/status/")).kind, Route::Kind::not_found);
  EXPECT_EQ(route({"DELETE", "/api/status", {}, {}}).kind, Route::Kind::not_found);
  EXPECT_EQ(route({"GET", "/api/stop", {}, {}}).kind, Route::Kind::not_found);
  const Route stop = route({"POST", "/api/stop", {}, {}});
  ASSERT_EQ(stop.kind, Route::Kind::command);
  EXPECT_EQ(stop.command, Command::Kind::stop);
}

TEST(ApiRequest, BodiesBecomeCommandsOrA400Message) {
  EXPECT_EQ(parse_command(Command::Kind::reward, R"({"reward": -0.25})").reward, -0.25);
  EXPECT_EQ(parse_command(Command::Kind::mode, R"({"mode": "run"})").mode, Mode::run);
  const Command move = parse_command(Command::Kind::move, R"({"object": "beacon", "x": 1, "y": -2})");
  EXPECT_EQ(move.object, "beacon");
  EXPECT_EQ(move.position.y, -2.0);
  EXPECT_NO_THROW(parse_command(Command::Kind::save, " \r\n"));
  EXPECT_NO_THROW(parse_command(Command::Kind::save, "{}"));
  for (const char* body : {R"({"reward": "1"})", R"({"reward": 1, "x": 0})", "", "[1]", "1e999"}) {
    EXPECT_THROW(parse_command(Command::Kind::reward, body), std::invalid_argument) << body;
  }
  EXPECT_THROW(parse_command(Command::Kind::move, R"({"object": "target", "x": 10001, "y": 0})"),
               std::invalid_argument);
  EXPECT_THROW(parse_command(Command::Kind::reset, std::string(4097, ' ')), std::invalid_argument);
  EXPECT_EQ(parse_command(Command::Kind::unplug, R"({"motor": 2})").motor, 2u);
  for (const char* body : {R"({"motor": 0})", R"({"motor": 17})", R"({"motor": 1.5})",
                           R"({"motor": "2"})", "{}"}) {
    EXPECT_THROW(parse_command(Command::Kind::unplug, body), std::invalid_argument) << body;
  }
}

TEST(ApiRequest, UnplugIsACommandRoute) {
  const Route r = route({"POST", "/api/unplug", "", ""});
  EXPECT_EQ(r.kind, Route::Kind::command);
  EXPECT_EQ(r.command, Command::Kind::unplug);
  EXPECT_EQ(route({"GET", "/api/unplug", "", ""}).kind, Route::Kind::not_found);
}

TEST(ApiRequest, StopAndPausingAreStops) {
  EXPECT_TRUE(is_stop(parse_command(Command::Kind::stop, "")));
  EXPECT_TRUE(is_stop(parse_command(Command::Kind::mode, R"({"mode": "paused"})")));
  EXPECT_FALSE(is_stop(parse_command(Command::Kind::mode, R"({"mode": "train"})")));
  EXPECT_FALSE(is_stop(parse_command(Command::Kind::reward, R"({"reward": 0})")));
}

}  // namespace
}  // namespace fido::serve
