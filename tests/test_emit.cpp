// What `generate` writes (generator/emit.hpp) when the model's file name or description is
// hostile: no character of them reaches a generated file except as printable ASCII, so none
// can end a comment and turn the rest of the name into code (issue: code ran from a model
// file's name), and none can make the code read differently from how it compiles.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <cstdio>

#include "emit.hpp"
#include "process.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

namespace fs = std::filesystem;

/// planar2r's model file under another robot name: not bundled, so `eval` compiles it.
std::string unbundled_model_text() {
  std::string text = test::read_text(test::robot_path("planar2r"));
  const std::size_t at = text.find("name: planar2r\n");
  EXPECT_NE(at, std::string::npos);
  return text.replace(at, 15, "name: armx\n");
}

/// A character a hostile name or description may hold, as UTF-8, and how the banners show it.
struct Hostile {
  std::string utf8, shown;
};

/// Line breaks (LF, CR, NEL, U+2028, U+2029), the bidirectional controls (U+202A-202E,
/// U+2066-2069), other non-printables (TAB, ESC, DEL, U+200B), '\' (a line splice at the end
/// of a `//` comment) and a byte that is not UTF-8.
std::vector<Hostile> hostile_characters() {
  std::vector<Hostile> out = {{"\n", "<U+000A>"},         {"\r", "<U+000D>"},
                              {"\t", "<U+0009>"},         {"\x1b", "<U+001B>"},
                              {"\x7f", "<U+007F>"},       {"\\", "<U+005C>"},
                              {"\xc2\x85", "<U+0085>"},   {"\xe2\x80\x8b", "<U+200B>"},
                              {"\xe2\x80\xa8", "<U+2028>"}, {"\xe2\x80\xa9", "<U+2029>"},
                              {"\xff", "<0xFF>"}};
  const auto add = [&](unsigned first, unsigned last) {
    for (unsigned c = first; c <= last; ++c) {
      const char utf8[] = {'\xe2', static_cast<char>(0x80 | (c >> 6 & 0x3f)),
                           static_cast<char>(0x80 | (c & 0x3f)), 0};
      char shown[16];
      std::snprintf(shown, sizeof shown, "<U+%04X>", c);
      out.push_back({utf8, shown});
    }
  };
  add(0x202A, 0x202E);
  add(0x2066, 0x2069);
  return out;
}

/// Index of the first byte of `text` that is neither printable ASCII nor a newline, or npos.
std::size_t first_unprintable(const std::string& text) {
  const auto it = std::find_if(text.begin(), text.end(),
                               [](char c) { return c != '\n' && (c < 0x20 || c > 0x7e); });
  return it == text.end() ? std::string::npos : static_cast<std::size_t>(it - text.begin());
}

TEST(Emit, HostileFileNamesAndDescriptionsReachEveryFileAsPrintableAscii) {
  const std::string text = unbundled_model_text();
  const Generated plain = generate(load_model_text(text, "/models/armx.yaml"));
  for (const Hostile& h : hostile_characters()) {
    SCOPED_TRACE("character shown as " + h.shown);
    // The character in the file's name and, where the loader lets it through, its description.
    const std::string name = "arm" + h.utf8 + "x.yaml";
    std::string described = text;
    described.replace(described.find("description: ") + 13, 0, "Bad" + h.utf8 + "Arm ");
    Model model = load_model_text(text, "/models/" + name);
    try {
      model = load_model_text(described, "/models/" + name);
    } catch (const ModelError&) {  // the loader rejects it in a description: fine too
    }
    const Generated g = generate(model);
    for (const auto& [file, content, reference] :
         {std::tuple{"hpp", &g.header, &plain.header}, std::tuple{"cpp", &g.source, &plain.source},
          std::tuple{"tex", &g.latex, &plain.latex}}) {
      SCOPED_TRACE(file);
      const std::size_t bad = first_unprintable(*content);
      EXPECT_EQ(bad, std::string::npos) << "at " << bad << ": " << content->substr(bad, 40);
      // No line was added or cut: a line break in the name did not end its comment.
      EXPECT_EQ(std::count(content->begin(), content->end(), '\n'),
                std::count(reference->begin(), reference->end(), '\n'));
      EXPECT_NE(content->find("arm" + h.shown + "x.yaml"), std::string::npos);
      EXPECT_EQ(content->find("/models"), std::string::npos);  // the folder is left out
    }
    if (model.description.find("Bad" + h.utf8) != std::string::npos) {
      EXPECT_NE(g.header.find("// Bad" + h.shown + "Arm "), std::string::npos);
    }
  }
}

TEST(Emit, GenerateDoesNotFollowAPlantedTemporaryFile) {
  const fs::path dir =
      fs::temp_directory_path() / ("dhgen-test-emit-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "out" / "armx");
  test::write_text(dir / "armx.yaml", unbundled_model_text());
  test::write_text(dir / "victim", "precious\n");
  // The names the previous writer used for its temporaries, planted as symlinks to a victim.
  for (const char* ext : {".hpp", ".cpp", ".tex"})
    fs::create_symlink(dir / "victim", dir / "out" / "armx" / ("armx" + std::string(ext) + ".tmp"));

  const auto generate_into = [&](const fs::path& out) {
    const ProcessResult r = run_process({DHGEN_BINARY, "generate", (dir / "armx.yaml").string(),
                                         "-o", out.string(), "--latex", "--quiet"});
    EXPECT_TRUE(r.ok()) << r.describe({});
  };
  generate_into(dir / "out");
  generate_into(dir / "reference");  // an empty folder
  EXPECT_EQ(test::read_text(dir / "victim"), "precious\n");
  for (const char* ext : {".hpp", ".cpp", ".tex"}) {
    const std::string file = "armx" + std::string(ext);
    const std::string out = test::read_text(dir / "out" / "armx" / file);
    const std::string reference = test::read_text(dir / "reference" / "armx" / file);
    EXPECT_FALSE(fs::is_symlink(dir / "out" / "armx" / file)) << file;
    EXPECT_GT(out.size(), 1000u) << file;
    // The .tex's term order differs from run to run; its banner and size do not.
    if (file == "armx.tex")
      EXPECT_EQ(out.substr(0, out.find('\n')), reference.substr(0, reference.find('\n')));
    else
      EXPECT_EQ(out, reference) << file;
  }
  fs::remove_all(dir);
}

TEST(Emit, EvalOfAModelWhoseNameHoldsCodeRunsNoneOfIt) {
  // The reproduction, and a variant whose code survives being pasted twice into one
  // file (the banner names the file twice): on the version with the defect it created `owned`.
  const std::string names[] = {
      "arm\n#include <cstdlib>\nstatic int x = std::system(\"touch owned\");\n#pragma x.yaml",
      "arm\n#ifndef P\n#define P\n#include <cstdlib>\nstatic int x = std::system(\"touch owned\");"
      "\n#endif\n#pragma x.yaml",
      "arm\r#include <cstdlib>\rstatic int x = std::system(\"touch owned\");\r#pragma x.yaml"};
  const fs::path base =
      fs::temp_directory_path() / ("dhgen-test-owned-" + std::to_string(::getpid()));
  for (std::size_t i = 0; i < std::size(names); ++i) {
    SCOPED_TRACE(i);
    const fs::path dir = base / std::to_string(i);
    fs::remove_all(dir);
    fs::create_directories(dir / "work");
    test::write_text(dir / "work" / names[i], unbundled_model_text());
    ::setenv("DHGEN_CACHE", (dir / "cache").c_str(), 1);  // its own: the file name is compiled in
    ProcessOptions options;
    options.directory = dir / "work";
    options.log = dir / "log";
    const ProcessResult r =
        run_process({DHGEN_BINARY, "eval", names[i], "--q", "0.1,0.2"}, options);
    EXPECT_TRUE(r.ok()) << r.describe(options) << "\n" << test::read_text(dir / "log");
    EXPECT_NE(test::read_text(dir / "log").find("armx (generated backend)"), std::string::npos)
        << test::read_text(dir / "log");
    EXPECT_FALSE(fs::exists(dir / "work" / "owned"));
    EXPECT_FALSE(fs::exists(dir / "cache" / "owned"));
  }
  ::unsetenv("DHGEN_CACHE");
  fs::remove_all(base);
}

}  // namespace
}  // namespace dhgen
