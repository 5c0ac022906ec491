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

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/cli_support.hpp"
#include "support/test_support.hpp"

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
    // A cached map is warm: the server's first jps plan on it builds the jump table.
    doc["stats"].erase("precompute_ms");
    doc["stats"].erase("precompute_bytes");
    for (const char* phase : {"load_ms", "smooth_ms", "metrics_ms"}) doc["stats"].erase(phase);
    return doc;
}

/// A field of /proc/PID/status in KiB ("VmRSS:" resident now, "VmHWM:" its peak), -1 if none.
long status_kib(pid_t pid, const std::string& field) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind(field, 0) == 0) return std::stol(line.substr(field.size()));
    return -1;
}
long vm_rss_kib(pid_t pid) { return status_kib(pid, "VmRSS:"); }

/// `saco ARGS` (a short-lived command): its exit code and outputs.
test::CliRun saco_run(const std::string& args) {
    const fs::path scratch =
        fs::temp_directory_path() / ("saco_serve_run_" + std::to_string(::getpid()));
    fs::create_directories(scratch);
    test::CliRun r = test::run_saco(args, scratch);
    fs::remove_all(scratch);
    return r;
}

/// A connected socket to 127.0.0.1:port, its reads timing out after `seconds`.
int connect_to(int port, double seconds = 15.0) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd < 0) return -1;
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
        ::close(fd);
        return -1;
    }
    timeval tv{static_cast<long>(seconds),
               static_cast<long>((seconds - static_cast<long>(seconds)) * 1e6)};
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    return fd;
}

bool send_all(int fd, const std::string& bytes) {
    std::size_t sent = 0;
    while (sent < bytes.size()) {
        const ssize_t n = ::send(fd, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
        if (n <= 0) return false;
        sent += static_cast<std::size_t>(n);
    }
    return true;
}

/// Everything the server sends until it closes the connection or the read times out.
std::string read_to_end(int fd) {
    std::string out;
    char buf[65536];
    ssize_t n = 0;
    while ((n = ::recv(fd, buf, sizeof buf, 0)) > 0) out.append(buf, static_cast<std::size_t>(n));
    return out;
}

/// Sends `bytes` on a new connection and returns what the server answered until it closed.
std::string http_exchange(int port, const std::string& bytes, double seconds = 15.0) {
    const int fd = connect_to(port, seconds);
    if (fd < 0) return "(no connection)";
    send_all(fd, bytes);
    std::string out = read_to_end(fd);
    ::close(fd);
    return out;
}

/// The status of an answer's first status line ("HTTP/1.1 403 Forbidden" -> 403), 0 if none.
int status_of(const std::string& answer) {
    if (answer.rfind("HTTP/1.1 ", 0) != 0 || answer.size() < 12) return 0;
    return std::atoi(answer.c_str() + 9);
}

/// FNV-1a 64 of the bytes: the server names an upload by it.
std::string upload_name(const std::string& bytes, const std::string& ext) {
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
    return "upload/" + std::string(hex) + ext;
}

/// A running `saco serve`; stopped with SIGTERM at the end.
class ServerProcess {
  public:
    /// `tmpdir`: the server's TMPDIR (where it keeps its uploads), when not empty.
    explicit ServerProcess(std::vector<std::string> extra, const std::string& tmpdir = {}) {
        std::signal(SIGPIPE, SIG_IGN);
        dir_ = fs::temp_directory_path() /
               ("saco_serve_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        std::vector<std::string> args{"serve", "--port", "0"};
        args.insert(args.end(), extra.begin(), extra.end());
        const char* old_tmp = std::getenv("TMPDIR");
        const std::string saved = old_tmp != nullptr ? old_tmp : "";
        if (!tmpdir.empty()) ::setenv("TMPDIR", tmpdir.c_str(), 1);
        pid_ = test::spawn_saco(args, dir_ / "out", dir_ / "err");
        if (!tmpdir.empty()) {
            if (old_tmp != nullptr) {
                ::setenv("TMPDIR", saved.c_str(), 1);
            } else {
                ::unsetenv("TMPDIR");
            }
        }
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
    /// `sig` (SIGTERM), then the exit code (-1: killed by a signal or still running after 10 s).
    int terminate(int sig = SIGTERM) {
        ::kill(pid_, sig);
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
        std::signal(SIGPIPE, SIG_IGN);  // a server closing on a refused body: EPIPE, not death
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
    // The cached map's planner objects are reused: jps's table was built by its first plan
    // there (above), not again.
    const auto again =
        post_plan(*c, {{"map", "paper/paper20_recon.txt"}, {"planner", "jps"}, {"start", {1, 1}}});
    ASSERT_TRUE(again);
    ASSERT_EQ(again->status, 200) << again->body;
    EXPECT_FALSE(json::parse(again->body)["stats"].contains("precompute_bytes")) << again->body;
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
        if (m["name"] == "ros/depot.yaml") {
            EXPECT_EQ(m["format"], "ros");
        }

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
        if (row0[static_cast<std::size_t>(x)] == '1') {
            EXPECT_EQ(cells[static_cast<std::size_t>(x)], '1');
        }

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
    const auto r = c->Post("/api/maps?name=mine.txt", text, "application/octet-stream");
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
    expect_error(c->Post("/api/maps?name=mine.exe", text, "application/octet-stream"), 400,
                 "extension");
    expect_error(c->Post("/api/maps?name=bad.txt", "0 2\n", "application/octet-stream"), 400,
                 "bad cell");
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
    // Every file of web/viewer/ (the page, its style and each of its ES modules), byte for byte.
    const fs::path web = fs::path(SACO_SOURCE_DIR) / "web" / "viewer";
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(web))
        if (e.is_regular_file()) files.push_back(e.path().filename().string());
    std::sort(files.begin(), files.end());
    ASSERT_GT(files.size(), 3u);  // index.html, viewer.css and the modules
    const auto type_of = [](const std::string& file) {
        const std::string ext = fs::path(file).extension().string();
        return ext == ".html" ? "text/html" : ext == ".js" ? "text/javascript" : "text/css";
    };
    for (const std::string& file : files) {
        SCOPED_TRACE(file);
        const auto r = c->Get("/" + file);
        ASSERT_TRUE(r);
        EXPECT_EQ(r->status, 200);
        EXPECT_EQ(r->get_header_value("Content-Type").rfind(type_of(file), 0), 0u);
        EXPECT_EQ(r->get_header_value("X-Content-Type-Options"), "nosniff");
        EXPECT_EQ(r->body, test::slurp(web / file));
    }
    const auto root = c->Get("/");
    ASSERT_TRUE(root);
    EXPECT_EQ(root->status, 200);
    EXPECT_EQ(root->get_header_value("Content-Type").rfind("text/html", 0), 0u);
    EXPECT_EQ(root->body, test::slurp(web / "index.html"));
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
    const auto u =
        server_->client()->Post("/api/maps?name=big.txt", body, "application/octet-stream");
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

// --- who may ask: the Host and Origin of a request, the content types of its writes ----------

TEST_F(ServeTest, AForeignHostIsRefused) {
    const int port = server_->port();
    const auto get = [&](const std::string& host) {
        return http_exchange(
            port, "GET /api/maps HTTP/1.1\r\nHost: " + host + "\r\nConnection: close\r\n\r\n");
    };
    const std::string p = std::to_string(port);
    // DNS rebinding: a hostile name resolved to 127.0.0.1 reaches the server under that name.
    for (const std::string& host :
         std::vector<std::string>{"attacker.example:" + p, "attacker.example", "127.0.0.1",
                                  "localhost:1", "127.0.0.1:" + p + ".evil.example"}) {
        SCOPED_TRACE(host);
        const std::string a = get(host);
        EXPECT_EQ(status_of(a), 403) << a;
        EXPECT_NE(a.find("is not a name of this server"), std::string::npos) << a;
        EXPECT_EQ(a.find("\"maps\""), std::string::npos);
    }
    for (const std::string& host : std::vector<std::string>{"127.0.0.1:" + p, "localhost:" + p,
                                                            "LOCALHOST:" + p, "[::1]:" + p}) {
        SCOPED_TRACE(host);
        EXPECT_EQ(status_of(get(host)), 200);
    }
    // The page itself too.
    EXPECT_EQ(status_of(http_exchange(port, "GET / HTTP/1.1\r\nHost: evil.example:" + p +
                                                "\r\nConnection: close\r\n\r\n")),
              403);
}

TEST_F(ServeTest, CrossOriginWritesAreRefused) {
    const int port = server_->port();
    const std::string p = std::to_string(port);
    const std::string plan = R"({"map": "paper/paper20_recon.txt", "planner": "astar"})";
    const auto post = [&](const std::string& target, const std::string& extra,
                          const std::string& body) {
        return http_exchange(port, "POST " + target + " HTTP/1.1\r\nHost: 127.0.0.1:" + p + "\r\n" +
                                       extra + "Content-Length: " + std::to_string(body.size()) +
                                       "\r\nConnection: close\r\n\r\n" + body);
    };
    // What a page of another site can send without a preflight, and a foreign Origin.
    const std::string map_bytes = "0 0 0\n0 0 0\n";
    struct Case {
        std::string target, headers;
    };
    const std::vector<Case> refused = {
        {"/api/plan", "Content-Type: text/plain\r\n"},
        {"/api/plan", "Content-Type: application/x-www-form-urlencoded\r\n"},
        {"/api/plan", "Content-Type: multipart/form-data; boundary=x\r\n"},
        {"/api/plan", ""},
        {"/api/plan", "Content-Type: application/json\r\nOrigin: http://evil.example\r\n"},
        {"/api/plan", "Content-Type: application/json\r\nOrigin: null\r\n"},
        {"/api/plan", "Content-Type: application/json\r\nOrigin: http://127.0.0.1:1\r\n"},
        {"/api/plan", "Content-Type: application/json\r\nSec-Fetch-Site: cross-site\r\n"},
        {"/api/plan", "Content-Type: application/json\r\nSec-Fetch-Site: same-site\r\n"},
        {"/api/maps?name=evil.txt", "Content-Type: text/plain\r\n"},
        {"/api/maps?name=evil.txt", "Content-Type: application/x-www-form-urlencoded\r\n"},
        {"/api/maps?name=evil.txt", "Content-Type: multipart/form-data; boundary=x\r\n"},
        {"/api/maps?name=evil.txt", ""},
        {"/api/maps?name=evil.txt",
         "Content-Type: application/octet-stream\r\nOrigin: http://evil.example\r\n"},
    };
    for (const Case& c : refused) {
        SCOPED_TRACE(c.target + " " + c.headers);
        const std::string a = post(c.target, c.headers, c.target == "/api/plan" ? plan : map_bytes);
        EXPECT_EQ(status_of(a), 403) << a;
        EXPECT_NE(a.find("{\"error\":"), std::string::npos) << a;
        EXPECT_EQ(a.find("\"metrics\""), std::string::npos) << "the plan ran";
    }
    // None of the refused uploads was stored.
    auto client = server_->client();
    const auto stored = client->Get("/api/maps/" + upload_name(map_bytes, ".txt"));
    ASSERT_TRUE(stored);
    EXPECT_EQ(stored->status, 404) << stored->body;
    // Reads from another site's page are refused too (the page could not read them anyway).
    EXPECT_EQ(status_of(http_exchange(port,
                                      "GET /api/maps/paper/paper20_recon.txt HTTP/1.1\r\nHost: "
                                      "127.0.0.1:" +
                                          p +
                                          "\r\nOrigin: http://evil.example\r\nConnection: "
                                          "close\r\n\r\n")),
              403);
    // The server's own origin and the viewer's content types pass.
    EXPECT_EQ(status_of(post("/api/plan",
                             "Content-Type: application/json; charset=utf-8\r\nOrigin: "
                             "http://127.0.0.1:" +
                                 p + "\r\nSec-Fetch-Site: same-origin\r\n",
                             plan)),
              200);
    EXPECT_EQ(status_of(post("/api/maps?name=ok.txt",
                             "Content-Type: application/octet-stream\r\nOrigin: "
                             "http://localhost:" +
                                 p + "\r\n",
                             map_bytes)),
              201);
    // No preflight is granted.
    const std::string options = http_exchange(
        port, "OPTIONS /api/plan HTTP/1.1\r\nHost: 127.0.0.1:" + p +
                  "\r\nOrigin: http://evil.example\r\nAccess-Control-Request-Method: POST\r\n"
                  "Connection: close\r\n\r\n");
    EXPECT_GE(status_of(options), 403) << options;
    EXPECT_EQ(options.find("Access-Control-Allow"), std::string::npos) << options;
}

// --- the HTTP layer: sizes, deadlines, pipelining, UTF-8 --------------------------------------

TEST_F(ServeTest, PipelinedRequestsAreAnsweredInOrder) {
    const std::string host = "Host: 127.0.0.1:" + std::to_string(server_->port()) + "\r\n";
    const std::string a = http_exchange(
        server_->port(), "GET /api/planners HTTP/1.1\r\n" + host + "\r\n" +
                             "GET /nothing HTTP/1.1\r\n" + host + "\r\n" +
                             "GET /api/maps HTTP/1.1\r\n" + host + "Connection: close\r\n\r\n");
    std::vector<int> statuses;
    for (std::size_t pos = 0; (pos = a.find("HTTP/1.1 ", pos)) != std::string::npos; ++pos)
        statuses.push_back(std::atoi(a.c_str() + pos + 9));
    EXPECT_EQ(statuses, (std::vector<int>{200, 404, 200})) << a.substr(0, 400);
    EXPECT_NE(a.find("\"maps\""), std::string::npos);
}

TEST_F(ServeTest, InvalidUtf8IsABadRequest) {
    auto c = server_->client();
    for (const char* path : {"/api/maps/%ff%fe.txt", "/api/maps/paper%2F%c0%af.txt",
                             "/api/maps/%ed%a0%80.txt", "/api/maps/a%2"}) {
        SCOPED_TRACE(path);
        const auto r = c->Get(path);
        ASSERT_TRUE(r);
        EXPECT_EQ(r->status, 400) << r->body;
        EXPECT_EQ(r->body.find("type_error"), std::string::npos) << r->body;
    }
    const auto u = c->Post("/api/maps?name=%ff.txt", "0 0\n", "application/octet-stream");
    ASSERT_TRUE(u);
    EXPECT_EQ(u->status, 400) << u->body;
    const auto p = c->Post("/api/plan", "{\"map\": \"\xff\xfe.txt\"}", "application/json");
    ASSERT_TRUE(p);
    EXPECT_EQ(p->status, 400) << p->body;
}

TEST_F(ServeTest, APlanAsksForNoMoreThreadsThanTheMachineHas) {
    auto c = server_->client();
    expect_error(post_plan(*c, {{"map", "paper/paper20_recon.txt"}, {"threads", 256}}), 400,
                 "threads 256 is over this server's limit");
}

/// A server whose body limit is 1 MiB.
class ServeSizes : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        server_ = new ServerProcess({"--maps", kMaps, "--max-body", "1"});
        ASSERT_GT(server_->port(), 0) << server_->err();
    }
    static void TearDownTestSuite() { delete server_; }
    static std::string host() {
        return "Host: 127.0.0.1:" + std::to_string(server_->port()) + "\r\n";
    }
    static inline ServerProcess* server_ = nullptr;
};

TEST_F(ServeSizes, AChunkedBodyIsHeldToTheBodyLimit) {
    const long before = vm_rss_kib(server_->pid());
    const int fd = connect_to(server_->port());
    ASSERT_GE(fd, 0);
    ASSERT_TRUE(send_all(fd, "POST /api/plan HTTP/1.1\r\n" + host() +
                                 "Content-Type: application/json\r\nTransfer-Encoding: "
                                 "chunked\r\n\r\n"));
    // 64 chunks of 1 MiB: the server answers 413 once it is past 1 MiB and stops reading.
    const std::string chunk = "100000\r\n" + std::string(1u << 20, ' ') + "\r\n";
    int sent = 0;
    while (sent < 64 && send_all(fd, chunk)) ++sent;
    const std::string a = read_to_end(fd);
    ::close(fd);
    EXPECT_EQ(status_of(a), 413) << a.substr(0, 200) << " after " << sent << " chunks";
    EXPECT_NE(a.find("--max-body"), std::string::npos);
    EXPECT_LT(vm_rss_kib(server_->pid()) - before, 16 * 1024);
}

TEST_F(ServeSizes, TheHeaderBlockIsLimited) {
    const long before = vm_rss_kib(server_->pid());
    const int fd = connect_to(server_->port());
    ASSERT_GE(fd, 0);
    ASSERT_TRUE(send_all(fd, "GET /api/maps HTTP/1.1\r\n" + host()));
    // Up to 190 MiB of headers; the server answers 431 after 64 KiB.
    const std::string line = "X-Filler: " + std::string(1000, 'a') + "\r\n";
    std::string mib;
    while (mib.size() < (1u << 20)) mib += line;
    int sent = 0;
    while (sent < 190 && send_all(fd, mib)) ++sent;
    const std::string a = read_to_end(fd);
    ::close(fd);
    EXPECT_EQ(status_of(a), 431) << a.substr(0, 200) << " after " << sent << " MiB";
    EXPECT_LT(sent, 190);
    EXPECT_LT(vm_rss_kib(server_->pid()) - before, 16 * 1024);
    // Many small header fields are limited by count.
    std::string many = "GET /api/maps HTTP/1.1\r\n" + host();
    for (int i = 0; i < 200; ++i) many += "X-" + std::to_string(i) + ": 1\r\n";
    EXPECT_EQ(status_of(http_exchange(server_->port(), many + "\r\n")), 431);
}

TEST_F(ServeSizes, ExpectContinueIsRefusedBeforeAnOversizedBody) {
    const int fd = connect_to(server_->port());
    ASSERT_GE(fd, 0);
    ASSERT_TRUE(send_all(fd, "POST /api/plan HTTP/1.1\r\n" + host() +
                                 "Content-Type: application/json\r\nContent-Length: 2097152\r\n"
                                 "Expect: 100-continue\r\n\r\n"));
    const std::string a = read_to_end(fd);
    ::close(fd);
    EXPECT_EQ(status_of(a), 413) << a;
    EXPECT_EQ(a.find("100 Continue"), std::string::npos) << a;
    // Within the limit: 100 Continue, then the answer.
    const int ok = connect_to(server_->port());
    ASSERT_GE(ok, 0);
    const std::string body = R"({"map": "paper/paper20_recon.txt", "planner": "astar"})";
    ASSERT_TRUE(send_all(
        ok, "POST /api/plan HTTP/1.1\r\n" + host() +
                "Content-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) +
                "\r\nExpect: 100-continue\r\nConnection: close\r\n\r\n"));
    char buf[256];
    const ssize_t n = ::recv(ok, buf, sizeof buf, 0);
    ASSERT_GT(n, 0);
    EXPECT_EQ(std::string(buf, static_cast<std::size_t>(n)).rfind("HTTP/1.1 100 Continue\r\n", 0),
              0u);
    ASSERT_TRUE(send_all(ok, body));
    const std::string answer = read_to_end(ok);
    ::close(ok);
    EXPECT_EQ(status_of(answer), 200) << answer.substr(0, 200);
}

TEST(ServeProcessTest, SlowClientsDoNotStarveTheServer) {
    ServerProcess s({"--maps", kMaps, "--workers", "2", "--queue", "16"});
    ASSERT_GT(s.port(), 0) << s.err();
    // 40 connections trickling a request one byte every 2 s: more than the server's threads.
    constexpr int kSlow = 40;
    std::vector<int> fds;
    for (int i = 0; i < kSlow; ++i) {
        const int fd = connect_to(s.port(), 1.0);
        ASSERT_GE(fd, 0);
        fds.push_back(fd);
    }
    const std::string request = "GET /api/planners HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
    const auto t0 = std::chrono::steady_clock::now();
    const auto elapsed = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    std::vector<bool> closed(kSlow, false);
    std::vector<double> closed_at(kSlow, 0.0);
    std::atomic<bool> done{false};
    std::thread trickle([&] {
        for (std::size_t k = 0; k < request.size() && !done.load(); ++k) {
            for (int i = 0; i < kSlow; ++i) {
                if (closed[static_cast<std::size_t>(i)]) continue;
                if (::send(fds[static_cast<std::size_t>(i)], &request[k], 1, MSG_NOSIGNAL) != 1) {
                    closed[static_cast<std::size_t>(i)] = true;
                    closed_at[static_cast<std::size_t>(i)] = elapsed();
                }
            }
            for (int w = 0; w < 20 && !done.load(); ++w)
                std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
    });
    // Meanwhile others are answered at once.
    double worst = 0.0;
    for (int i = 0; i < 12; ++i) {
        const auto a = std::chrono::steady_clock::now();
        auto c = s.client();
        const auto r = c->Get("/api/planners");
        ASSERT_TRUE(r);
        EXPECT_EQ(r->status, 200);
        worst = std::max(
            worst, std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
    EXPECT_LT(worst, 1.0) << "a client waited " << worst << " s behind the slow ones";
    // Each slow connection is answered 408 (or closed) by its whole-request deadline of 5 s.
    for (int i = 0; i < kSlow; ++i) {
        const std::string a = read_to_end(fds[static_cast<std::size_t>(i)]);
        if (!a.empty()) {
            EXPECT_EQ(status_of(a), 408) << a.substr(0, 100);
        }
    }
    const double cut = elapsed();
    done.store(true);
    trickle.join();
    for (int fd : fds) ::close(fd);
    EXPECT_LT(cut, 9.0) << "the slow connections were not cut within the request deadline";
}

TEST(ServeProcessTest, ASecondServerOnAPortInUseIsRefused) {
    ServerProcess first({"--maps", kMaps});
    ASSERT_GT(first.port(), 0) << first.err();
    const auto r = saco_run("serve --port " + std::to_string(first.port()) + " --maps " + kMaps);
    EXPECT_EQ(r.code, 1) << r.out << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("error: cannot listen on 127.0.0.1:" + std::to_string(first.port())),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("in use"), std::string::npos) << r.err;
    // The first one still serves every request.
    for (int i = 0; i < 10; ++i) {
        const auto g = first.client()->Get("/api/planners");
        ASSERT_TRUE(g);
        EXPECT_EQ(g->status, 200);
    }
}

TEST(ServeProcessTest, AnAddressThatCannotBeBoundIsOneErrorLine) {
    // 192.0.2.0/24 is reserved for documentation: no interface of this machine has it.
    const auto r = saco_run("serve --host 192.0.2.1 --port 0");
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("error: cannot listen on 192.0.2.1", 0), 0u) << r.err;
}

TEST(ServeProcessTest, EveryStopSignalRemovesTheUploads) {
    for (const int sig : {SIGHUP, SIGINT, SIGTERM, SIGQUIT, SIGUSR1}) {
        SCOPED_TRACE(sig);
        const fs::path tmp =
            fs::temp_directory_path() /
            ("saco_serve_tmp_" + std::to_string(::getpid()) + "_" + std::to_string(sig));
        fs::remove_all(tmp);
        fs::create_directories(tmp);
        ServerProcess s({"--maps", kMaps}, tmp.string());
        ASSERT_GT(s.port(), 0) << s.err();
        const auto u =
            s.client()->Post("/api/maps?name=a.txt", "0 0\n0 0\n", "application/octet-stream");
        ASSERT_TRUE(u);
        EXPECT_EQ(u->status, 201);
        EXPECT_FALSE(fs::is_empty(tmp));
        EXPECT_EQ(s.terminate(sig), 0) << s.err();
        EXPECT_TRUE(fs::is_empty(tmp)) << "the uploads folder was left in " << tmp;
        fs::remove_all(tmp);
    }
}

TEST(ServeProcessTest, ScenesAreRasterisedUnderTheBudgetAndTheGate) {
    // A scene of a few hundred kilobytes whose filling costs minutes: 2000 squares over a
    // 4000 x 4000 map.
    std::string scene = R"({"cell_size": 1, "bounds": [0, 0, 4000, 4000], "obstacles": [)";
    for (int i = 0; i < 2000; ++i) {
        if (i > 0) scene += ",";
        scene += R"({"type": "polygon", "points": [[0, 0], [4000, 0], [4000, 4000], [0, 4000]]})";
    }
    scene += "]}";
    ServerProcess s({"--maps", kMaps, "--workers", "2", "--time-budget", "1"});
    ASSERT_GT(s.port(), 0) << s.err();
    std::vector<int> statuses(2, -1);
    std::vector<double> seconds(2, 0.0);
    std::vector<std::thread> uploads;
    for (int i = 0; i < 2; ++i) {
        uploads.emplace_back([&, i] {
            const auto t0 = std::chrono::steady_clock::now();
            // Two different scenes (the upload is named by its bytes).
            const std::string mine = scene + std::string(static_cast<std::size_t>(i), ' ');
            const auto r =
                s.client()->Post("/api/maps?name=slow.json", mine, "application/octet-stream");
            seconds[static_cast<std::size_t>(i)] =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            if (r) statuses[static_cast<std::size_t>(i)] = r->status;
        });
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const auto t0 = std::chrono::steady_clock::now();
    const auto p =
        s.client()->Post("/api/plan", R"({"map": "paper/paper20_recon.txt", "planner": "astar"})",
                         "application/json");
    const double plan_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (auto& t : uploads) t.join();
    ASSERT_TRUE(p);
    EXPECT_EQ(p->status, 200);
    EXPECT_LT(plan_s, 3.0) << "the plan waited behind the uploads";
    for (int i = 0; i < 2; ++i) {
        EXPECT_EQ(statuses[static_cast<std::size_t>(i)], 503);
        EXPECT_LT(seconds[static_cast<std::size_t>(i)], 4.0);
    }
}

TEST(ServeProcessTest, ConcurrentGetsOfALargeMapShareOneDocument) {
    // A 4096 x 4096 PGM (16.8 M cells) under --max-memory 512: twenty clients fetch it at once.
    const fs::path dir =
        fs::temp_directory_path() / ("saco_serve_big_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    {
        std::ofstream out(dir / "big.pgm", std::ios::binary);
        out << "P5\n4096 4096\n255\n";
        std::string row(4096, '\xff');
        for (int x = 0; x < 4096; x += 64) row[static_cast<std::size_t>(x)] = '\0';
        for (int y = 0; y < 4096; ++y) out << row;
    }
    ServerProcess s({"--maps", dir.string(), "--max-memory", "512", "--workers", "2"});
    ASSERT_GT(s.port(), 0) << s.err();
    constexpr int kClients = 20;
    std::vector<int> status(kClients, -1);
    std::vector<std::size_t> sizes(kClients, 0);
    std::vector<std::thread> threads;
    for (int i = 0; i < kClients; ++i) {
        threads.emplace_back([&, i] {
            const auto r = s.client()->Get("/api/maps/big.pgm");
            if (r) {
                status[static_cast<std::size_t>(i)] = r->status;
                sizes[static_cast<std::size_t>(i)] = r->body.size();
            }
        });
    }
    for (auto& t : threads) t.join();
    for (int i = 0; i < kClients; ++i) {
        EXPECT_TRUE(status[static_cast<std::size_t>(i)] == 200 ||
                    status[static_cast<std::size_t>(i)] == 503)
            << status[static_cast<std::size_t>(i)];
        if (status[static_cast<std::size_t>(i)] == 200) {
            EXPECT_GT(sizes[static_cast<std::size_t>(i)], 4096u * 4096u);
        }
    }
    const long peak = status_kib(s.pid(), "VmHWM:");
    std::printf("20 concurrent GETs of a 16.8 M-cell map: peak resident %ld MiB\n", peak / 1024);
    if (!test::kInstrumented) {
        EXPECT_LT(peak, 512 * 1024) << "peak " << peak / 1024 << " MiB";
    }
    fs::remove_all(dir);
}

// --- ROS yamls: an image must lie beside its yaml -----------------------------------------------

TEST(ServeYaml, AnImageMustLieBesideItsYaml) {
    const fs::path base =
        fs::temp_directory_path() / ("saco_serve_yaml_" + std::to_string(::getpid()));
    fs::remove_all(base);
    const fs::path maps = base / "maps", outside = base / "outside";
    fs::create_directories(maps / "ok");
    fs::create_directories(outside);
    const std::string pgm = "P2\n3 2\n255\n255 0 255\n255 255 255\n";
    std::ofstream(maps / "ok" / "map.pgm") << pgm;
    std::ofstream(outside / "secret.pgm") << pgm;
    const auto yaml = [](const std::string& image) {
        return "image: " + image +
               "\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 0\n"
               "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
    };
    std::ofstream(maps / "ok" / "map.yaml") << yaml("map.pgm");
    std::ofstream(maps / "abs.yaml") << yaml((outside / "secret.pgm").string());
    std::ofstream(maps / "rel.yaml") << yaml("../outside/secret.pgm");
    std::ofstream(maps / "missing.yaml") << yaml("/nonexistent/secret.pgm");
    std::ofstream(maps / "proc.yaml") << yaml("/proc/self/environ");
    std::ofstream(maps / "link.yaml") << yaml("link.pgm");
    // A yaml whose origin is refused (a yaw that once looped for ever) is not served either.
    std::ofstream(maps / "ok" / "yaw.yaml")
        << "image: map.pgm\nresolution: 0.5\norigin: [-10, -10, 1e300]\n";
    fs::create_symlink(outside / "secret.pgm", maps / "link.pgm");
    ServerProcess s({"--maps", maps.string()});
    ASSERT_GT(s.port(), 0) << s.err();
    auto c = s.client();
    const auto list = c->Get("/api/maps");
    ASSERT_TRUE(list);
    const json listed = json::parse(list->body)["maps"];
    ASSERT_EQ(listed.size(), 1u) << listed;
    EXPECT_EQ(listed[0]["name"], "ok/map.yaml");
    for (const char* name :
         {"abs.yaml", "rel.yaml", "missing.yaml", "proc.yaml", "link.yaml", "ok/yaw.yaml"})
        EXPECT_NE(s.err().find("warning: --maps: '" + std::string(name) + "' is not served"),
                  std::string::npos)
            << name << ": " << s.err();
    // Refused by name, each with the same words whether or not the file exists.
    std::vector<std::string> messages;
    for (const auto& [name, image] : std::vector<std::pair<std::string, std::string>>{
             {"abs.yaml", (outside / "secret.pgm").string()},
             {"rel.yaml", "../outside/secret.pgm"},
             {"missing.yaml", "/nonexistent/secret.pgm"},
             {"proc.yaml", "/proc/self/environ"},
             {"link.yaml", "link.pgm"}}) {
        SCOPED_TRACE(name);
        const auto r = c->Get("/api/maps/" + name);
        ASSERT_TRUE(r);
        EXPECT_EQ(r->status, 400) << r->body;
        std::string m = json::parse(r->body)["error"];
        EXPECT_EQ(m.find("255"), std::string::npos);
        const std::size_t at = m.find(image);
        ASSERT_NE(at, std::string::npos) << m;
        m.replace(at, image.size(), "IMAGE");
        const std::size_t file = m.find(name);
        ASSERT_NE(file, std::string::npos) << m;
        m.replace(file, name.size(), "NAME");
        messages.push_back(m);
    }
    for (const std::string& m : messages) EXPECT_EQ(m, messages.front());
    const auto yaw = c->Get("/api/maps/ok/yaw.yaml");
    ASSERT_TRUE(yaw);
    EXPECT_EQ(yaw->status, 400) << yaw->body;
    EXPECT_NE(yaw->body.find("origin yaw 1e+300 is not within"), std::string::npos) << yaw->body;
    const auto ok = c->Get("/api/maps/ok/map.yaml");
    ASSERT_TRUE(ok);
    EXPECT_EQ(ok->status, 200) << ok->body;

    // An upload's image must be an upload, named by the name the server gave it.
    std::vector<std::string> upload_messages;
    for (const std::string& image :
         {std::string("/etc/passwd"), std::string("/root"), std::string("/nonexistent.pgm"),
          std::string("/proc/self/environ"), std::string("../x.pgm"),
          (outside / "secret.pgm").string()}) {
        SCOPED_TRACE(image);
        const auto r = c->Post("/api/maps?name=m.yaml", yaml(image), "application/octet-stream");
        ASSERT_TRUE(r);
        EXPECT_EQ(r->status, 400) << r->body;
        std::string m = json::parse(r->body)["error"];
        EXPECT_EQ(m.find("root:"), std::string::npos);
        const std::size_t at = m.find(image);
        ASSERT_NE(at, std::string::npos) << m;
        m.replace(at, image.size(), "IMAGE");
        upload_messages.push_back(m.substr(m.find(": ") + 2));
    }
    for (const std::string& m : upload_messages) EXPECT_EQ(m, upload_messages.front());
    const auto img = c->Post("/api/maps?name=m.pgm", pgm, "application/octet-stream");
    ASSERT_TRUE(img);
    ASSERT_EQ(img->status, 201) << img->body;
    const std::string image_name = json::parse(img->body)["name"].get<std::string>().substr(7);
    const auto y = c->Post("/api/maps?name=m.yaml", yaml(image_name), "application/octet-stream");
    ASSERT_TRUE(y);
    ASSERT_EQ(y->status, 201) << y->body;
    EXPECT_EQ(json::parse(y->body)["cells"], "010000");
    EXPECT_EQ(s.terminate(), 0);
    fs::remove_all(base);
}

// --- cost layers: a costmap is named as a map is, confined to the served folders ----------------

TEST(ServeCosts, ACostmapIsNamedAsAMapIs) {
    const fs::path base =
        fs::temp_directory_path() / ("saco_serve_costs_" + std::to_string(::getpid()));
    fs::remove_all(base);
    const fs::path maps = base / "maps", outside = base / "outside";
    fs::create_directories(maps / "m");
    fs::create_directories(outside);
    // A lethal column with a gap in the middle row, whose cell costs 200.
    const std::string costs = "P2\n5 3\n255\n0 0 254 0 0\n0 0 200 0 0\n0 0 254 0 0\n";
    std::ofstream(maps / "m" / "map.txt") << "0 0 0 0 0\n0 0 0 0 0\n0 0 0 0 0\n";
    std::ofstream(maps / "m" / "costs.pgm") << costs;
    std::ofstream(maps / "m" / "costs.yaml")
        << "image: costs.pgm\nresolution: 1\norigin: [0, 0, 0]\n";
    std::ofstream(maps / "escape.yaml")
        << "image: ../outside/secret.pgm\nresolution: 1\norigin: [0, 0, 0]\n";
    std::ofstream(outside / "secret.pgm") << costs;
    fs::create_symlink(outside / "secret.pgm", maps / "link.pgm");
    ServerProcess s({"--maps", maps.string()});
    ASSERT_GT(s.port(), 0) << s.err();
    auto c = s.client();
    const auto plan = [&](json body) {
        body["map"] = "m/map.txt";
        body["planner"] = "astar";
        body["start"] = {0, 1};
        body["goal"] = {4, 1};
        const auto r = c->Post("/api/plan", body.dump(), "application/json");
        EXPECT_TRUE(r);
        return r ? std::make_pair(r->status, json::parse(r->body)) : std::make_pair(0, json());
    };
    const double expected = 4.0 + 2.0 * 200.0 / 252.0;
    // Binary first: the map prepared without costs is cached, and is not the costed one.
    auto [status, doc] = plan({});
    ASSERT_EQ(status, 200) << doc;
    EXPECT_TRUE(doc["costs"].is_null());
    for (const char* name : {"m/costs.pgm", "m/costs.yaml"}) {
        SCOPED_TRACE(name);
        std::tie(status, doc) = plan({{"costmap", name},
                                      {"cost_travel_multiplier", 2},
                                      {"resolution", 1},
                                      {"origin", {0, 0}}});
        ASSERT_EQ(status, 200) << doc;
        EXPECT_NEAR(doc["metrics"]["path_cost"].get<double>(), expected, 1e-12) << doc;
        EXPECT_EQ(doc["costs"]["source"], "costmap");
        EXPECT_EQ(doc["costs"]["costmap"], name);  // as the client named it
    }
    std::tie(status, doc) = plan({{"inflation_radius", 1.5}, {"cost_travel_multiplier", 1}});
    ASSERT_EQ(status, 200) << doc;
    EXPECT_EQ(doc["costs"]["source"], "inflation");
    // Outside the folders: refused by name, in the words of an unknown map, before any read.
    for (const std::string& name :
         {std::string("../outside/secret.pgm"), (outside / "secret.pgm").string(),
          std::string("m/../../outside/secret.pgm"), std::string("link.pgm"),
          std::string("/etc/passwd"), std::string("upload/0123456789abcdef.pgm")}) {
        SCOPED_TRACE(name);
        std::tie(status, doc) = plan({{"costmap", name}});
        EXPECT_EQ(status, 404) << doc;
        const std::string m = doc["error"];
        EXPECT_NE(m.find("unknown costmap"), std::string::npos) << m;
        EXPECT_EQ(m.find("254"), std::string::npos) << m;
    }
    // A yaml in the folder whose image is outside it: refused before the image is opened.
    std::tie(status, doc) = plan({{"costmap", "escape.yaml"}});
    EXPECT_EQ(status, 400) << doc;
    const std::string m = doc["error"];
    EXPECT_NE(m.find("escape.yaml:1: image '../outside/secret.pgm' is not a file in the map's "
                     "folder"),
              std::string::npos)
        << m;
    EXPECT_EQ(m.find(base.string()), std::string::npos) << m;  // no server path
    EXPECT_EQ(s.terminate(), 0);
    fs::remove_all(base);
}

}  // namespace
}  // namespace saco
