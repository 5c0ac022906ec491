// saco serve end to end: the server as a child process (`--port 0`, the listening line read
// back), spoken to with cpp-httplib's client: the API against the CLI's own documents, every
// error path, the bounds (body size, workers and queue, slow clients) and a clean SIGTERM.

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/cli_support.hpp"

namespace saco {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kMaps = SACO_MAPS_DIR;

/// `saco ARGS` run in folder `cwd`: its stdout.
std::string saco_stdout(const std::string& args, const std::string& cwd,
                        const char* redirect = " 2>/dev/null") {
    const std::string cmd = "cd '" + cwd + "' && '" + SACO_EXE + "' " + args + redirect;
    std::string out;
    if (FILE* p = ::popen(cmd.c_str(), "r")) {
        char buf[65536];
        std::size_t n = 0;
        while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
        ::pclose(p);
    }
    return out;
}

/// The timings differ from run to run; everything else must be equal.
json without_timings(json doc) {
    doc["stats"].erase("runtime_ms");
    doc["stats"].erase("setup_ms");
    return doc;
}

long vm_rss_kib(pid_t pid) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
    return -1;
}

/// A running `saco serve`; stopped with SIGTERM at the end.
class ServerProcess {
  public:
    explicit ServerProcess(std::vector<std::string> extra) {
        dir_ = fs::temp_directory_path() /
               ("saco_serve_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        std::vector<std::string> args{"serve", "--port", "0"};
        args.insert(args.end(), extra.begin(), extra.end());
        pid_ = test::spawn_saco(args, dir_ / "out", dir_ / "err");
        const std::regex line(R"(^saco serve: listening on http://[0-9.]+:(\d+)/\n$)");
        for (int i = 0; i < 1000 && port_ == 0; ++i) {  // 10 s
            std::smatch m;
            const std::string out = test::slurp(dir_ / "out");
            if (std::regex_match(out, m, line)) port_ = std::stoi(m[1]);
            int status = 0;
            if (port_ == 0 && ::waitpid(pid_, &status, WNOHANG) == pid_) {
                pid_ = -1;
                break;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
    }
    ~ServerProcess() {
        if (pid_ > 0) {
            ::kill(pid_, SIGKILL);
            ::waitpid(pid_, nullptr, 0);
        }
        fs::remove_all(dir_);
    }
    int port() const { return port_; }
    pid_t pid() const { return pid_; }
    std::string err() const { return test::slurp(dir_ / "err"); }
    std::unique_ptr<httplib::Client> client() const {
        auto c = std::make_unique<httplib::Client>("127.0.0.1", port_);
        c->set_read_timeout(60, 0);
        c->set_write_timeout(60, 0);
        c->set_connection_timeout(30, 0);
        return c;
    }
    /// SIGTERM, then the exit code (-1: killed by a signal or still running after 10 s).
    int terminate() {
        ::kill(pid_, SIGTERM);
        for (int i = 0; i < 1000; ++i) {
            int status = 0;
            if (::waitpid(pid_, &status, WNOHANG) == pid_) {
                pid_ = -1;
                return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        return -1;
    }

  private:
    static inline int counter_ = 0;
    fs::path dir_;
    pid_t pid_ = -1;
    int port_ = 0;
};

class ServeTest : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        // A second maps folder: a map of its own, and a link to a file outside it.
        extra_ = new fs::path(fs::temp_directory_path() /
                              ("saco_serve_maps_" + std::to_string(::getpid())));
        fs::remove_all(*extra_);
        fs::create_directories(*extra_ / "inner");
        std::ofstream(*extra_ / "inner" / "small.txt") << "0 0 0\n0 1 0\n0 0 0\n";
        const fs::path outside = fs::temp_directory_path() /
                                 ("saco_serve_outside_" + std::to_string(::getpid()) + ".txt");
        std::ofstream(outside) << "0 0\n0 0\n";
        fs::create_symlink(outside, *extra_ / "out.txt");
        fs::create_symlink("/etc", *extra_ / "etc");
        server_ = new ServerProcess(
            {"--maps", kMaps, "--maps", extra_->string(), "--workers", "2", "--queue", "4"});
        ASSERT_GT(server_->port(), 0) << server_->err();
    }
    static void TearDownTestSuite() {
        delete server_;
        fs::remove(fs::temp_directory_path() /
                   ("saco_serve_outside_" + std::to_string(::getpid()) + ".txt"));
        fs::remove_all(*extra_);
        delete extra_;
    }
    void SetUp() override { ASSERT_GT(server_->port(), 0); }

    static httplib::Result post_plan(httplib::Client& c, const json& body) {
        return c.Post("/api/plan", body.dump(), "application/json");
    }
    /// The status and the error message of a request expected to fail.
    static void expect_error(const httplib::Result& r, int status, const std::string& fragment) {
        ASSERT_TRUE(r) << httplib::to_string(r.error());
        EXPECT_EQ(r->status, status) << r->body;
        const json doc = json::parse(r->body, nullptr, false);
        ASSERT_TRUE(doc.is_object() && doc.contains("error") && doc["error"].is_string())
            << r->body;
        EXPECT_NE(doc["error"].get<std::string>().find(fragment), std::string::npos)
            << doc["error"];
        EXPECT_EQ(doc["error"].get<std::string>().find("error: "), std::string::npos);
    }

    static inline ServerProcess* server_ = nullptr;
    static inline fs::path* extra_ = nullptr;
};

TEST_F(ServeTest, PlannersAreTheCliDocument) {
    auto c = server_->client();
    const auto r = c->Get("/api/planners");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
    EXPECT_EQ(r->body, saco_stdout("planners --json", kMaps));
}

TEST_F(ServeTest, PlanIsTheCliDocument) {
    auto c = server_->client();
    struct Case {
        std::string map, planner;
        std::string cli_extra;
        json request_extra;
    };
    // Free cells of depot's map.
    const std::string kDepot = " --start 419,99 --goal 274,197";
    const json kStart = {"start", {419, 99}}, kGoal = {"goal", {274, 197}};
    const std::vector<Case> cases = {
        {"paper/paper20_recon.txt", "saco", "", json::object()},
        {"paper/paper20_recon.txt",
         "astar",
         "--smooth curve --connectivity 4",
         {{"smooth", "curve"}, {"connectivity", 4}}},
        {"paper/paper20_recon.txt",
         "jps",
         "--start 1,1 --seed 4",
         {{"start", {1, 1}}, {"seed", 4}}},
        {"ros/depot.yaml",
         "saco",
         "--param iterations=5 --param ants=10 --seed 9" + kDepot,
         {{"params", {{"iterations", 5}, {"ants", 10}}}, {"seed", 9}, kStart, kGoal}},
        {"ros/depot.yaml", "astar", "--inflate 2" + kDepot, {{"inflate", 2}, kStart, kGoal}},
        {"ros/depot.yaml",
         "jps",
         "--seed 5 --inflation-rule centre --inflate 1.5" + kDepot,
         {{"seed", 5}, {"inflation_rule", "centre"}, {"inflate", 1.5}, kStart, kGoal}},
    };
    for (const Case& k : cases) {
        SCOPED_TRACE(k.planner + " on " + k.map);
        const std::string cli = saco_stdout(
            "plan " + k.map + " --planner " + k.planner + " " + k.cli_extra + " --json -", kMaps);
        const json expected = json::parse(cli, nullptr, false);
        ASSERT_TRUE(expected.is_object()) << cli;
        json request = k.request_extra;
        request["map"] = k.map;
        request["planner"] = k.planner;
        const auto r = post_plan(*c, request);
        ASSERT_TRUE(r);
        ASSERT_EQ(r->status, 200) << r->body;
        const json got = json::parse(r->body);
        EXPECT_EQ(without_timings(got), without_timings(expected));
        EXPECT_EQ(got["status"], "solved");
    }
    // The paper's map with saco's defaults: 28.63 cells.
    const auto r = post_plan(*c, {{"map", "paper20_recon.txt"}});  // a unique bare name
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    const json doc = json::parse(r->body);
    EXPECT_NEAR(doc["metrics"]["length"].get<double>(), 28.63, 0.005);
    EXPECT_FALSE(doc.contains("iterations"));
}

TEST_F(ServeTest, TraceGivesIterationsAndPheromone) {
    auto c = server_->client();
    const auto r = post_plan(*c, {{"map", "paper/paper20_recon.txt"},
                                  {"params", {{"stagnation", 0}, {"iterations", 25}}},
                                  {"trace", {{"every", 10}, {"pheromone_size", 8}}}});
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    const json doc = json::parse(r->body);
    ASSERT_TRUE(doc["iterations"].is_array());
    const json& it = doc["iterations"];
    ASSERT_EQ(it.size(), 3u);  // 10, 20 and the last, 25
    EXPECT_EQ(it[0]["iteration"], 10);
    EXPECT_EQ(it[1]["iteration"], 20);
    EXPECT_EQ(it[2]["iteration"], 25);
    for (const json& f : it) {
        // 20 cells a side in blocks of 3: 7 x 7.
        EXPECT_EQ(f["pheromone"]["width"], 7);
        EXPECT_EQ(f["pheromone"]["height"], 7);
        ASSERT_EQ(f["pheromone"]["values"].size(), 49u);
        EXPECT_GT(f["pheromone"]["max"].get<double>(), 0.0);
        EXPECT_FALSE(f["best_path"].empty());
    }
    EXPECT_EQ(it.back()["best_path"], doc["path"]);
    EXPECT_NEAR(it.back()["best_length"].get<double>(), doc["metrics"]["length"].get<double>(),
                1e-9);
    // A non-colony planner has no iterations.
    const auto a = post_plan(
        *c, {{"map", "paper/paper20_recon.txt"}, {"planner", "astar"}, {"trace", {{"every", 1}}}});
    ASSERT_TRUE(a);
    EXPECT_EQ(a->status, 200);
    EXPECT_FALSE(json::parse(a->body).contains("iterations"));
}

TEST_F(ServeTest, MapsAreListedAndServed) {
    auto c = server_->client();
    const auto r = c->Get("/api/maps");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200);
    const json doc = json::parse(r->body);
    std::vector<std::string> names;
    for (const json& m : doc["maps"]) names.push_back(m["name"]);
    EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
    const auto has = [&](const std::string& n) {
        return std::find(names.begin(), names.end(), n) != names.end();
    };
    EXPECT_TRUE(has("paper/paper20_recon.txt"));
    EXPECT_TRUE(has("ros/depot.yaml"));
    EXPECT_TRUE(has("inner/small.txt"));
    EXPECT_FALSE(has("ros/depot.pgm"));     // via its yaml
    EXPECT_FALSE(has("paper_paths.json"));  // not a scene
    EXPECT_FALSE(has("out.txt"));           // a link out of the folder
    for (const json& m : doc["maps"])
        if (m["name"] == "ros/depot.yaml") EXPECT_EQ(m["format"], "ros");

    const auto m = c->Get("/api/maps/paper/paper20_recon.txt?inflate=0.5");
    ASSERT_TRUE(m);
    ASSERT_EQ(m->status, 200) << m->body;
    const json map = json::parse(m->body);
    EXPECT_EQ(map["name"], "paper/paper20_recon.txt");
    EXPECT_EQ(map["format"], "matrix");
    EXPECT_EQ(map["width"], 20);
    EXPECT_EQ(map["height"], 20);
    EXPECT_EQ(map["default_start"], json({0, 0}));
    EXPECT_EQ(map["default_goal"], json({19, 19}));
    const std::string cells = map["cells"];
    ASSERT_EQ(cells.size(), 400u);
    EXPECT_NE(cells.find('1'), std::string::npos);
    EXPECT_NE(cells.find('2'), std::string::npos);  // blocked by the margin
    // Row 0 is the file's first row.
    std::ifstream in(kMaps + "/paper/paper20_recon.txt");
    std::string first;
    while (std::getline(in, first) && (first.empty() || first[0] == '#')) {
    }
    std::string row0;
    for (char ch : first)
        if (ch == '0' || ch == '1') row0 += ch;
    ASSERT_EQ(row0.size(), 20u);
    for (int x = 0; x < 20; ++x)
        if (row0[static_cast<std::size_t>(x)] == '1')
            EXPECT_EQ(cells[static_cast<std::size_t>(x)], '1');

    const auto ros = c->Get("/api/maps/ros%2Fdepot.yaml");
    ASSERT_TRUE(ros);
    ASSERT_EQ(ros->status, 200) << ros->body;
    const json rd = json::parse(ros->body);
    EXPECT_EQ(rd["frame"]["resolution"], 0.05);
    EXPECT_NE(rd["cells"].get<std::string>().find('1'), std::string::npos);
}

TEST_F(ServeTest, UploadIsPlannable) {
    auto c = server_->client();
    const std::string text = "0 0 0 0\n0 1 1 0\n0 0 0 0\n";
    const auto r = c->Post("/api/maps?name=mine.txt", text, "text/plain");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 201) << r->body;
    const json doc = json::parse(r->body);
    const std::string name = doc["name"];
    EXPECT_TRUE(std::regex_match(name, std::regex("upload/[0-9a-f]{16}\\.txt"))) << name;
    EXPECT_EQ(doc["cells"], "000001100000");
    const auto p = post_plan(*c, {{"map", name}, {"planner", "astar"}});
    ASSERT_TRUE(p);
    ASSERT_EQ(p->status, 200) << p->body;
    EXPECT_EQ(json::parse(p->body)["map"]["file"], name);
    expect_error(c->Post("/api/maps?name=mine.exe", text, "text/plain"), 400, "extension");
    expect_error(c->Post("/api/maps?name=bad.txt", "0 2\n", "text/plain"), 400, "bad cell");
}

TEST_F(ServeTest, ErrorsAreJsonWithTheirStatus) {
    auto c = server_->client();
    expect_error(c->Post("/api/plan", "{\"map\": ", "application/json"), 400, "invalid JSON");
    expect_error(post_plan(*c, {{"map", "paper/paper20_recon.txt"}, {"planer", "saco"}}), 400,
                 "unknown key 'planer'");
    expect_error(post_plan(*c, {{"planner", "saco"}}), 400, "'map' is required");
    expect_error(post_plan(*c, {{"map", "paper/paper20_recon.txt"}, {"params", {{"alpha", -5}}}}),
                 400, "alpha");
    expect_error(post_plan(*c, {{"map", "paper/paper20_recon.txt"}, {"planner", "sacoo"}}), 400,
                 "sacoo");
    expect_error(post_plan(*c, {{"map", "paper/paper20_recon.txt"}, {"threads", 0}}), 400,
                 "threads");
    expect_error(post_plan(*c, {{"map", "paper/paper20_recon.txt"}, {"start", {50, 0}}}), 400,
                 "start");
    // A blocked start: the CLI's message.
    const json map = json::parse(c->Get("/api/maps/paper/paper20_recon.txt")->body);
    const std::string cells = map["cells"];
    const std::size_t blocked = cells.find('1');
    ASSERT_NE(blocked, std::string::npos);
    const int bx = static_cast<int>(blocked % 20), by = static_cast<int>(blocked / 20);
    const std::string cli = saco_stdout("plan paper/paper20_recon.txt --start " +
                                            std::to_string(bx) + "," + std::to_string(by) + "",
                                        kMaps, " 2>&1 >/dev/null");
    ASSERT_EQ(cli.rfind("error: ", 0), 0u) << cli;
    const auto r = post_plan(*c, {{"map", "paper/paper20_recon.txt"}, {"start", {bx, by}}});
    expect_error(r, 400, "start");
    EXPECT_EQ(json::parse(r->body)["error"], cli.substr(7, cli.size() - 8));

    expect_error(post_plan(*c, {{"map", "nowhere.txt"}}), 404, "unknown map");
    expect_error(post_plan(*c, {{"map", "../data/maps/paper/paper20_recon.txt"}}), 404,
                 "unknown map");
    expect_error(post_plan(*c, {{"map", kMaps + "/paper/paper20_recon.txt"}}), 404, "unknown map");
    for (const char* path :
         {"/api/maps/..%2F..%2Fetc%2Fpasswd", "/api/maps/%2e%2e%2f%2e%2e%2fetc%2fpasswd",
          "/api/maps/%2e%2e/%2e%2e/etc/passwd", "/api/maps/%2Fetc%2Fpasswd",
          "/api/maps//etc/passwd", "/api/maps/out.txt", "/api/maps/etc/passwd",
          "/api/maps/paper/paper20_recon.txt%00", "/api/maps/paper", "/api/maps/nowhere.txt",
          "/api/maps/upload/0123456789abcdef.txt"}) {
        SCOPED_TRACE(path);
        const auto e = c->Get(path);
        ASSERT_TRUE(e);
        EXPECT_EQ(e->status, 404) << e->body;
        EXPECT_EQ(e->body.find("root:"), std::string::npos);
    }
    expect_error(c->Get("/api/maps/paper/paper20_recon.txt?inflate=-1"), 400, "inflate");
    expect_error(c->Get("/api/maps/paper/paper20_recon.txt?inflation_rule=round"), 400, "round");
    expect_error(c->Get("/api/nothing"), 404, "no such");
    // The map inside the second folder resolves; the link out of it does not.
    const auto ok = c->Get("/api/maps/inner/small.txt");
    ASSERT_TRUE(ok);
    EXPECT_EQ(ok->status, 200);
}

TEST_F(ServeTest, PageIsServedFromTheBinary) {
    auto c = server_->client();
    const std::pair<const char*, const char*> files[] = {
        {"/", "index.html"}, {"/viewer.js", "viewer.js"}, {"/viewer.css", "viewer.css"}};
    const std::pair<const char*, const char*> types[] = {
        {"/", "text/html"}, {"/viewer.js", "text/javascript"}, {"/viewer.css", "text/css"}};
    for (std::size_t i = 0; i < 3; ++i) {
        const auto r = c->Get(files[i].first);
        ASSERT_TRUE(r);
        EXPECT_EQ(r->status, 200);
        EXPECT_EQ(r->get_header_value("Content-Type").rfind(types[i].second, 0), 0u);
        EXPECT_EQ(r->body,
                  test::slurp(fs::path(SACO_SOURCE_DIR) / "web" / "viewer" / files[i].second));
    }
}

TEST_F(ServeTest, LargeBodyIsRefusedWithoutBeingHeld) {
    const long before = vm_rss_kib(server_->pid());
    ASSERT_GT(before, 0);
    auto c = server_->client();
    const std::string body(100u << 20, ' ');
    // The server answers 413 from the headers and closes: a client still sending the body may
    // see the close (a write error) before it reads the answer. Either way nothing was held.
    const auto refused = [](const httplib::Result& r) {
        return r ? r->status == 413 : r.error() == httplib::Error::Write;
    };
    const auto r = c->Post("/api/plan", body, "application/json");
    EXPECT_TRUE(refused(r)) << (r ? std::to_string(r->status) : httplib::to_string(r.error()));
    const long after = vm_rss_kib(server_->pid());
    EXPECT_LT(after - before, 50 * 1024) << before << " KiB -> " << after << " KiB";
    const auto u = server_->client()->Post("/api/maps?name=big.txt", body, "text/plain");
    EXPECT_TRUE(refused(u)) << (u ? std::to_string(u->status) : httplib::to_string(u.error()));
    EXPECT_LT(vm_rss_kib(server_->pid()) - before, 50 * 1024);
    const auto still = server_->client()->Get("/api/planners");
    ASSERT_TRUE(still);
    EXPECT_EQ(still->status, 200);
}

TEST_F(ServeTest, ConcurrentPlansAreAnsweredOrRefused) {
    constexpr int kRequests = 200;
    std::vector<int> status(kRequests, -1);
    std::vector<std::string> retry(kRequests);
    std::vector<std::thread> threads;
    const json body = {{"map", "paper/paper20_recon.txt"}, {"seed", 3}};
    for (int i = 0; i < kRequests; ++i) {
        threads.emplace_back([&, i] {
            auto c = server_->client();
            const auto t0 = std::chrono::steady_clock::now();
            const auto r = post_plan(*c, body);
            if (!r)
                std::printf(
                    "request %d: %s after %.3f s\n", i, httplib::to_string(r.error()).c_str(),
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
            if (r) {
                status[static_cast<std::size_t>(i)] = r->status;
                retry[static_cast<std::size_t>(i)] = r->get_header_value("Retry-After");
            }
        });
    }
    for (auto& t : threads) t.join();
    int ok = 0, busy = 0;
    for (int i = 0; i < kRequests; ++i) {
        const int s = status[static_cast<std::size_t>(i)];
        EXPECT_TRUE(s == 200 || s == 503) << "request " << i << ": " << s;
        ok += s == 200;
        if (s == 503) {
            ++busy;
            EXPECT_EQ(retry[static_cast<std::size_t>(i)], "1");
        }
    }
    EXPECT_GT(ok, 0);
    std::printf("200 concurrent plans: %d answered, %d refused with 503\n", ok, busy);
    auto c = server_->client();
    const auto r = c->Get("/api/planners");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
}

TEST_F(ServeTest, SlowClientBlocksNoOneAndIsCut) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    ASSERT_GE(fd, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(server_->port()));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    const std::string half =
        "POST /api/plan HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 100\r\n\r\n{\"map\": ";
    ASSERT_EQ(::send(fd, half.data(), half.size(), 0), static_cast<ssize_t>(half.size()));
    const auto t0 = std::chrono::steady_clock::now();
    // Others are answered meanwhile.
    auto c = server_->client();
    for (int i = 0; i < 3; ++i) {
        const auto r = c->Get("/api/planners");
        ASSERT_TRUE(r);
        EXPECT_EQ(r->status, 200);
    }
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(3));
    // The server cuts the slow one after its read timeout: the socket reads end of file.
    timeval tv{15, 0};
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    char buf[4096];
    ssize_t n = 0;
    while ((n = ::recv(fd, buf, sizeof buf, 0)) > 0) {
    }
    EXPECT_EQ(n, 0) << "the connection was not closed by the server";
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(12));
    ::close(fd);
}

TEST(ServeProcessTest, SigtermEndsTheServerCleanly) {
    ServerProcess s({"--maps", kMaps});
    ASSERT_GT(s.port(), 0) << s.err();
    {
        auto c = s.client();
        const auto r = c->Get("/api/maps");
        ASSERT_TRUE(r);
        EXPECT_EQ(r->status, 200);
    }
    EXPECT_EQ(s.terminate(), 0) << s.err();
    EXPECT_EQ(s.err(), "");
}

TEST(ServeProcessTest, OtherHostWarns) {
    ServerProcess s({"--host", "0.0.0.0", "--maps", kMaps});
    ASSERT_GT(s.port(), 0) << s.err();
    EXPECT_EQ(s.err().rfind("warning: --host 0.0.0.0 is not a loopback address", 0), 0u) << s.err();
    EXPECT_EQ(s.terminate(), 0);
}

}  // namespace
}  // namespace saco
