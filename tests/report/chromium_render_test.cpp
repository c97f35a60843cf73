// End to end: `tandem plan scenes/paper-case1.yaml`, `tandem report`, then the report rendered
// by headless Chromium (screenshot and DOM after the scripts ran); the playback's JavaScript
// kinematics computed in the page against kin::chain_frames; and a screenshot of a rotated
// obstacle, whose pixels must form a turned square. Skipped only when no Chromium is installed
// (Debian: apt-get install -y chromium).
//
// Tolerances: the page's frames agree with kin::chain_frames to 1e-9 m and rad (the same
// formula in IEEE doubles: measured differences are 1e-15, a few roundings of sin and cos,
// which may differ by an ulp between V8 and glibc). Screenshot shapes: the fill of a square
// turned by 45 degrees covers half its bounding box, an axis-aligned one all of it; anti-aliased
// edge pixels (about 2 px of a 110 px square) move these by a few percent, so the bounds are
// 0.5 +- 0.08 and > 0.9, and the turned square's box is sqrt(2) = 1.414 +- 0.05 times as wide.

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <png.h>

#include <nlohmann/json.hpp>

#include <tandem/planning/plan.hpp>
#include <tandem/report/report.hpp>

#include "support/cli_path.hpp"
#include "kinematics/planar_kinematics.hpp"
#include "report/report_fixture.hpp"

namespace tandem {
namespace {

namespace fs = std::filesystem;
using namespace tandem::testing;

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

int run(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The Chromium binary: $TANDEM_CHROMIUM, else the first of the usual names on PATH; "" if none.
std::string find_chromium() {
  if (const char* env = std::getenv("TANDEM_CHROMIUM"); env && *env) return env;
  for (const char* name : {"chromium", "chromium-browser", "google-chrome", "google-chrome-stable"}) {
    const std::string probe = std::string("command -v ") + name + " >/dev/null 2>&1";
    if (run(probe) == 0) return name;
  }
  return "";
}

std::string chromium_command(const std::string& chromium, const std::string& profile) {
  return "timeout 180 " + quote(chromium) +
         " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking"
         " --disable-component-update --disable-sync --disable-dev-shm-usage --hide-scrollbars --user-data-dir=" +
         quote(profile);
}

/// Width and height from a PNG's IHDR chunk; {0, 0} when the file is not a PNG.
std::pair<unsigned, unsigned> png_size(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  unsigned char h[24] = {};
  in.read(reinterpret_cast<char*>(h), sizeof h);
  const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!in || !std::equal(sig, sig + 8, h)) return {0, 0};
  auto be = [&](int o) { return (unsigned(h[o]) << 24) | (unsigned(h[o + 1]) << 16) | (unsigned(h[o + 2]) << 8) | h[o + 3]; };
  return {be(16), be(20)};
}

/// RGBA pixels of a PNG (libpng's simplified API); empty when it cannot be read.
struct Image {
  unsigned width = 0, height = 0;
  std::vector<unsigned char> rgba;
};

Image read_png(const std::string& file) {
  Image image;
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, file.c_str())) return image;
  png.format = PNG_FORMAT_RGBA;
  image.rgba.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.rgba.data(), 0, nullptr)) return {};
  image.width = png.width;
  image.height = png.height;
  return image;
}

/// The frames the page computed (JSON written by the driving script) against kin::chain_frames
/// of the same samples (the page's own data, full precision).
void expect_page_frames_match(const std::string& report_html, const std::string& page_frames, const SceneModel& scene) {
  const nlohmann::json data = nlohmann::json::parse(element_text(report_html, "<script type=\"application/json\" id=\"pb-data\">"));
  const nlohmann::json frames = nlohmann::json::parse(page_frames);
  ASSERT_GE(frames.size(), 8u);
  auto expect_frame = [](const nlohmann::json& js, const kin::Frame2<double>& cpp, const std::string& what) {
    EXPECT_NEAR(js.at("x").get<double>(), cpp.origin.x, 1e-9) << what;
    EXPECT_NEAR(js.at("y").get<double>(), cpp.origin.y, 1e-9) << what;
    EXPECT_NEAR(js.at("h").get<double>(), cpp.heading, 1e-9) << what;
  };
  for (const nlohmann::json& entry : frames) {
    const int i = entry.at("robot"), k = entry.at("frame");
    const nlohmann::json& r = data.at("robots")[i];
    const RobotModel& robot = scene.robots[i];
    std::vector<double> q = {r.at("x")[k], r.at("y")[k], r.at("th")[k], 0.0, 0.0};
    for (int j = 0; j < robot.joint_count(); ++j) q.push_back(r.at("q")[j][k]);
    const kin::ChainFrames<double> f = kin::chain_frames(robot, q.data());
    const nlohmann::json& js = entry.at("f");
    const std::string at = "robot " + std::to_string(i) + ", frame " + std::to_string(k);
    expect_frame(js.at("platform"), f.platform, at + ": platform");
    ASSERT_EQ(js.at("links").size(), static_cast<std::size_t>(robot.joint_count()));
    for (int j = 0; j < robot.joint_count(); ++j) expect_frame(js.at("links")[j], f.link[j], at + ": link " + std::to_string(j + 1));
    expect_frame(js.at("gripper"), f.gripper, at + ": gripper");
    expect_frame(js.at("object"), f.object, at + ": object");
  }
}

TEST(ChromiumRender, PaperCase1ReportRendersWithEveryFigure) {
  const std::string chromium = find_chromium();
  if (chromium.empty())
    GTEST_SKIP() << "Chromium is not installed (apt-get install -y chromium, or set TANDEM_CHROMIUM): "
                    "the headless rendering check of report.html is skipped";

  // A fixed folder (replaced on each run) so the screenshot can be looked at afterwards.
  const fs::path root = fs::temp_directory_path() / "tandem-report-render";
  fs::remove_all(root);
  fs::create_directories(root);
  const fs::path out = root / "plan", profile = root / "chromium-profile", png = root / "report.png",
                 dom = root / "dom.html";
  const std::string cli = tandem::test::cli_path();
  const std::string scene = std::string(TANDEM_SOURCE_DIR) + "/scenes/paper-case1.yaml";

  ASSERT_EQ(run(quote(cli) + " plan " + quote(scene) + " --out " + quote(out.string()) + " --quiet"), 0)
      << "tandem plan failed";
  ASSERT_TRUE(fs::exists(out / "trajectory.csv"));
  ASSERT_EQ(run(quote(cli) + " report " + quote(out.string())), 0) << "tandem report failed";
  const fs::path report = out / "report.html";
  ASSERT_TRUE(fs::exists(report));

  const std::string url = "file://" + fs::absolute(report).string();
  const std::string base = chromium_command(chromium, profile.string());
  ASSERT_EQ(run(base + " --window-size=1400,4000 --screenshot=" + quote(png.string()) + " " + quote(url) +
                " >" + quote((root / "screenshot.log").string()) + " 2>&1"),
            0)
      << "chromium --screenshot failed; see " << (root / "screenshot.log");
  ASSERT_TRUE(fs::exists(png)) << png;
  const auto [w, h] = png_size(png.string());
  EXPECT_EQ(w, 1400u);
  EXPECT_EQ(h, 4000u);
  // A blank 1400 x 4000 page compresses to a few kB; the figures make it far larger.
  EXPECT_GT(fs::file_size(png), 150000u) << "the screenshot looks blank: " << png;

  fs::remove_all(profile);
  ASSERT_EQ(run(base + " --virtual-time-budget=2000 --dump-dom " + quote(url) + " >" + quote(dom.string()) + " 2>" +
                quote((root / "dump-dom.log").string())),
            0)
      << "chromium --dump-dom failed; see " << (root / "dump-dom.log");
  const std::string html = read_text(dom.string());
  for (const char* id : {"fig-motion", "fig-joints", "fig-torques", "fig-manipulability", "fig-clearance",
                         "fig-playback", "summary-table"})
    EXPECT_NE(html.find(std::string("id=\"") + id + "\""), std::string::npos) << id << " not in " << dom;
  // The playback script ran: it marks its section and builds the moving parts.
  EXPECT_NE(html.find("data-playback-ready=\""), std::string::npos) << "the playback script did not run";
  EXPECT_NE(html.find("class=\"pb-beam\""), std::string::npos);
  EXPECT_EQ(count(html, "class=\"pb-arm\""), 2u);

  // The controls work: Play toggles to Pause; moving the slider to its end shows the final time.
  std::string page = read_text(report.string());
  const std::string drive =
      "<script>var s = document.getElementById('pb-slider'); s.value = s.max;"
      "s.dispatchEvent(new Event('input'));"
      "document.getElementById('pb-time').setAttribute('data-at-end', document.getElementById('pb-time').textContent);"
      "document.getElementById('pb-play').click();"
      // The playback's kinematics at four frames, for the comparison with kin::chain_frames.
      "var P = window.tandemPlayback, n = P.sample.length, out = [];"
      "[0, Math.floor(n / 3), Math.floor(2 * n / 3), n - 1].forEach(function (k) {"
      "  for (var i = 0; i < 2; ++i) out.push({robot: i, frame: k, f: P.frames(i, k)}); });"
      "var pre = document.createElement('pre'); pre.id = 'kin-check'; pre.textContent = JSON.stringify(out);"
      "document.body.appendChild(pre);</script></body>";
  page.replace(page.rfind("</body>"), 7, drive);
  const fs::path driven = out / "report-driven.html";
  write_text(driven.string(), page);
  fs::remove_all(profile);
  ASSERT_EQ(run(base + " --dump-dom " + quote("file://" + fs::absolute(driven).string()) + " >" +
                quote((root / "dom-driven.html").string()) + " 2>/dev/null"),
            0);
  const std::string driven_dom = read_text((root / "dom-driven.html").string());
  EXPECT_NE(driven_dom.find("id=\"pb-play\">Pause<"), std::string::npos) << "Play did not start the playback";
  const std::size_t at_end = driven_dom.find("data-at-end=\"t = ");
  ASSERT_NE(at_end, std::string::npos);
  EXPECT_EQ(driven_dom.find("data-at-end=\"t = 0.00 s"), std::string::npos) << "the slider did not move the playback";
  const std::string page_frames = element_text(driven_dom, "<pre id=\"kin-check\">");
  ASSERT_FALSE(page_frames.empty()) << "the page did not compute its frames";
  expect_page_frames_match(page, page_frames, load_scene(scene));

  std::cout << "report: " << report.string() << "\nscreenshot: " << png.string() << std::endl;
  RecordProperty("screenshot", png.string());
}

/// Pixels of the obstacle fill colour (#c9a27a, within anti-aliasing), in clusters separated
/// by more than 20 px along x: per cluster the pixel count and the bounding box.
struct Blob {
  long pixels = 0;
  unsigned x0 = ~0u, x1 = 0, y0 = ~0u, y1 = 0;
  double fill() const { return double(pixels) / ((x1 - x0 + 1.0) * (y1 - y0 + 1.0)); }
};

std::vector<Blob> obstacle_blobs(const Image& image) {
  std::vector<std::vector<unsigned>> columns(image.width);  // y of matching pixels per x
  for (unsigned y = 0; y < image.height; ++y)
    for (unsigned x = 0; x < image.width; ++x) {
      const unsigned char* p = &image.rgba[4 * (std::size_t(y) * image.width + x)];
      if (std::abs(p[0] - 201) <= 6 && std::abs(p[1] - 162) <= 6 && std::abs(p[2] - 122) <= 6) columns[x].push_back(y);
    }
  std::vector<Blob> blobs;
  unsigned last = 0;
  for (unsigned x = 0; x < image.width; ++x) {
    if (columns[x].empty()) continue;
    if (blobs.empty() || x > last + 20) blobs.emplace_back();
    Blob& b = blobs.back();
    b.pixels += static_cast<long>(columns[x].size());
    b.x0 = std::min(b.x0, x), b.x1 = x;
    b.y0 = std::min(b.y0, columns[x].front()), b.y1 = std::max(b.y1, columns[x].back());
    last = x;
  }
  return blobs;
}

TEST(ChromiumRender, ARotatedObstacleIsDrawnRotated) {
  const std::string chromium = find_chromium();
  if (chromium.empty()) GTEST_SKIP() << "Chromium is not installed: the screenshot check of a rotated obstacle is skipped";
  const fs::path root = fs::temp_directory_path() / "tandem-report-rotated";
  fs::remove_all(root);
  fs::create_directories(root);
  // paper-case1 with two 0.8 m square boxes clear of the motion (collision is off in that scene,
  // so they do not change it): one turned by pi/4 about z, one as it is.
  const SceneModel scene = fixture_scene(R"(obstacles:
  - name: turned
    box: {size_m: [0.8, 0.8, 1.0]}
    origin: {xyz_m: [2.5, -0.5, 0.5], rpy_rad: [0, 0, pi/4]}
  - name: straight
    box: {size_m: [0.8, 0.8, 1.0]}
    origin: {xyz_m: [4.8, -0.5, 0.5]}
)", "paper-case1");
  const PlanResult result = plan(scene);
  ASSERT_TRUE(result.converged) << result.message;
  std::string page = report_html(scene, result, nullptr);
  // Only the motion figure's obstacles stay visible: no text, poses, paths, grid or other figure.
  const std::string css =
      "<style>h1, .sub, section:not(#fig-motion), #fig-motion h2, #fig-motion p, #fig-motion .pose, "
      "#fig-motion .path, #fig-motion .goal, #fig-motion .grid { display: none !important; }</style></head>";
  page.replace(page.find("</head>"), 7, css);
  const fs::path html = root / "obstacles.html", png = root / "obstacles.png";
  write_text(html.string(), page);
  const std::string base = chromium_command(chromium, (root / "chromium-profile").string());
  ASSERT_EQ(run(base + " --window-size=1400,900 --screenshot=" + quote(png.string()) + " " +
                quote("file://" + html.string()) + " >" + quote((root / "screenshot.log").string()) + " 2>&1"),
            0)
      << "chromium --screenshot failed; see " << (root / "screenshot.log");
  const Image image = read_png(png.string());
  ASSERT_EQ(image.width, 1400u) << png;
  const std::vector<Blob> blobs = obstacle_blobs(image);
  ASSERT_EQ(blobs.size(), 2u) << "expected the two obstacles in " << png;
  const Blob &turned = blobs[0], &straight = blobs[1];  // x to the right: turned (x = 2.5 m) first
  EXPECT_GT(straight.pixels, 2000) << "the obstacles are drawn too small to judge: " << png;
  EXPECT_NEAR(turned.fill(), 0.5, 0.08) << "the turned obstacle does not look turned: " << png;
  EXPECT_GT(straight.fill(), 0.9) << png;
  EXPECT_NEAR(double(turned.x1 - turned.x0) / (straight.x1 - straight.x0), std::sqrt(2.0), 0.05) << png;
  std::cout << "screenshot: " << png.string() << std::endl;
}

}  // namespace
}  // namespace tandem
