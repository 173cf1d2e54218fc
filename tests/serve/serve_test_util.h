// Helpers for the server tests: a temporary folder with box models, an in-process server on an
// ephemeral loopback port, JSON requests through httplib::Client, and surface points of the
// boxes (whose geometry the tests know exactly).
#pragma once

#include "support/test_support.h"
#include "prehend/data/grasp_database.h"
#include "prehend/geometry/primitives.h"
#include "prehend/geometry/random.h"
#include "prehend/io/write_mesh.h"
#include "prehend/serve/server.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <httplib.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <thread>

namespace prehend::serve::test {

using nlohmann::json;

/// A fresh temporary folder named after the running test; removed at destruction.
struct TempDir : prehend::test::TempDir {
  TempDir() : prehend::test::TempDir("prehend_serve_") {}
};

/// The boxes the tests serve, centred at the origin (canonical frame = file frame), metres.
inline const std::map<std::string, geometry::Vec3>& box_sizes() {
  static const std::map<std::string, geometry::Vec3> sizes{
      {"box_a", geometry::Vec3(0.4, 0.3, 0.2)}, {"box_b", geometry::Vec3(0.25, 0.25, 0.6)}};
  return sizes;
}

/// Writes the boxes as binary STL into `dir` (created).
inline void write_box_models(const std::string& dir) {
  std::filesystem::create_directories(dir);
  for (const auto& [name, size] : box_sizes())
    io::write_stl_binary(geometry::make_box(size), dir + "/" + name + ".stl");
}

/// A random point on the +x face (right palm) or the -x face (left palm) of a box.
inline geometry::Vec3 side_point(const geometry::Vec3& size, bool right, geometry::Random& rng) {
  const geometry::Vec3 h = size / 2.0;
  return {right ? h.x() : -h.x(), rng.uniform(-0.9, 0.9) * h.y(), rng.uniform(-0.9, 0.9) * h.z()};
}

inline json pos(const geometry::Vec3& p) {
  return {{"position", {p.x(), p.y(), p.z()}}};
}

/// The server of `options` running in a background thread on a free loopback port.
class RunningServer {
 public:
  explicit RunningServer(ServerOptions options) {
    options.port = 0;
    options.host = "127.0.0.1";
    options.quiet = true;
    server_ = std::make_unique<Server>(std::move(options));
    port_ = server_->bind();
    thread_ = std::thread([this] { server_->run(); });
    for (int i = 0; i < 500 && !server_->running(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ~RunningServer() {
    server_->stop();
    thread_.join();
  }
  int port() const { return port_; }
  Server& server() { return *server_; }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_connection_timeout(5);
    c.set_read_timeout(30);
    c.set_write_timeout(30);
    return c;
  }

 private:
  std::unique_ptr<Server> server_;
  int port_ = 0;
  std::thread thread_;
};

struct Reply {
  int status = 0;  // 0: no answer at all
  json body;       // parsed JSON (null when the body is not JSON)
  std::string text;
};

inline Reply to_reply(const httplib::Result& r) {
  Reply out;
  if (!r) {
    out.text = "no answer: " + httplib::to_string(r.error());
    return out;
  }
  out.status = r->status;
  out.text = r->body;
  out.body = json::parse(r->body, nullptr, false);
  if (out.body.is_discarded()) out.body = nullptr;
  return out;
}

inline Reply post(httplib::Client& c, const std::string& path, const std::string& body) {
  return to_reply(c.Post(path.c_str(), body, "application/json"));
}
inline Reply post(httplib::Client& c, const std::string& path, const json& body) {
  return post(c, path, body.dump());
}
inline Reply get(httplib::Client& c, const std::string& path, const httplib::Headers& h = {}) {
  return to_reply(c.Get(path.c_str(), h));
}

inline std::int64_t grasp_rows(const std::string& db_path) {
  data::GraspDatabase db(db_path, data::OpenOptions{.create = false});
  return db.count_grasps(true);
}

}  // namespace prehend::serve::test
