// End to end: `tandem plan scenes/paper-case1.yaml`, `tandem report`, then the report rendered
// by headless Chromium (screenshot and DOM after the scripts ran). Skipped only when no
// Chromium is installed (Debian: apt-get install -y chromium).

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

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
  const std::string cli = TANDEM_CLI_PATH;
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
      "document.getElementById('pb-play').click();</script></body>";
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

  std::cout << "report: " << report.string() << "\nscreenshot: " << png.string() << std::endl;
  RecordProperty("screenshot", png.string());
}

}  // namespace
}  // namespace tandem
