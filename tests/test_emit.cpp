// What `generate` writes (generator/emit.hpp) when the model's file name or description is
// hostile: no character of them reaches a generated file except as printable ASCII, so none
// can end a comment and turn the rest of the name into code (issue: code ran from a model
// file's name), and none can make the code read differently from how it compiles.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "chain.hpp"
#include "derive.hpp"
#include "emit.hpp"
#include "support.hpp"
#include "system/process.hpp"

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
  std::vector<Hostile> out = {{"\n", "<U+000A>"},
                              {"\r", "<U+000D>"},
                              {"\t", "<U+0009>"},
                              {"\x1b", "<U+001B>"},
                              {"\x7f", "<U+007F>"},
                              {"\\", "<U+005C>"},
                              {"\xc2\x85", "<U+0085>"},
                              {"\xe2\x80\x8b", "<U+200B>"},
                              {"\xe2\x80\xa8", "<U+2028>"},
                              {"\xe2\x80\xa9", "<U+2029>"},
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
  const Generated plain = generate(load_model_text(text, "/models/armx.yaml"), {true});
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
    const Generated g = generate(model, {true});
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

TEST(Emit, AKernelBeyondItsBudgetIsAModelErrorNamingTheKernel) {
  // The default budget is far above what the bundled robots need (tests/hostile holds models
  // beyond it); a deliberately small one trips in the first kernel of the table.
  const Model model = load_model(test::robot_path("planar2r"));
  GenerateOptions options;
  options.budget.max_total_terms = 50;
  try {
    generate(model, options);
    ADD_FAILURE() << "generated";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.file, test::robot_path("planar2r"));
    EXPECT_GT(e.line, 0);
    EXPECT_NE(e.message.find("deriving kernel 'fk': its expressions would expand to more than 50 "
                             "terms in all, the budget of one derivation"),
              std::string::npos)
        << e.what();
  }
  const Chain chain = build_chain(model);
  try {
    derive_kernel(chain, "mass_matrix", Budget{2, 1000000});
    ADD_FAILURE() << "derived";
  } catch (const ExpressionTooLarge& e) {
    EXPECT_STREQ(e.what(),
                 "deriving kernel 'mass_matrix': an expression would expand to more than 2 "
                 "terms, the budget of one expression");
  }
}

TEST(Emit, SinAndCosOfParametersInsideAnglesArePrinted) {
  // `alpha: sin(l1)` makes cos(sin(l1)) a constant of the kernels: the angle sin(l1) has its
  // sine and cosine computed with the joint angles', from the parameters.
  std::string text = test::read_text(test::robot_path("planar2r"));
  text.replace(text.find("alpha: 0"), 8, "alpha: sin(l1)");
  const Generated g = generate(load_model_text(text, "planar2r.yaml"));
  EXPECT_NE(g.source.find("= std::cos(std::sin(p[0]));"), std::string::npos);
}

TEST(Emit, LatexGivesPerEntryClosedFormsWhereTheyStayReadable) {
  // planar2r (uniform rods about their joints, docs/methods.md §2): M_22 = m2 l2^2 / 3,
  // M_12 = M_21, g_2 = m2 g0 l2/2 cos(q1 + q2) (the whole check against the thesis:
  // test_latex.cpp).
  const Generated planar = generate(
      load_model_text(test::read_text(test::robot_path("planar2r")), "planar2r.yaml"), {true});
  EXPECT_NE(planar.latex.find("M_{2,2} &= \\frac{1}{3} l_{2}^{2} m_{2}"), std::string::npos);
  EXPECT_NE(planar.latex.find("M_{1,2} &= M_{2,1}"), std::string::npos);
  EXPECT_NE(planar.latex.find("g_{2} &= 4.905 l_{2} m_{2} \\cos(q_{1} + q_{2})"),
            std::string::npos);
  // No intermediate quantities in the polynomial kernels; M^-1 and the forward dynamics, ratios
  // of such polynomials, outgrow the limit even for the 2R and say so.
  const std::size_t inverse = planar.latex.find("\\subsection*{\\texttt{forward\\_dynamics}");
  ASSERT_NE(inverse, std::string::npos);
  EXPECT_GT(planar.latex.find("t_{"), inverse);
  ASSERT_EQ(planar.notes.size(), 3u);
  EXPECT_NE(planar.notes[0].find("forward_dynamics"), std::string::npos) << planar.notes[0];
  EXPECT_NE(planar.notes[1].find("mass_matrix_inverse"), std::string::npos) << planar.notes[1];
  EXPECT_NE(planar.notes[2].find("manipulability_gradient"), std::string::npos) << planar.notes[2];

  // The PUMA 560's mass matrix is too large to read entry by entry: its program instead, said so.
  const Generated puma = generate(
      load_model_text(test::read_text(test::robot_path("puma560")), "puma560.yaml"), {true});
  const std::size_t section = puma.latex.find("\\subsection*{\\texttt{mass\\_matrix}");
  ASSERT_NE(section, std::string::npos);
  EXPECT_EQ(puma.latex.find("\\emph{The closed forms exceed 400 expression nodes", section),
            puma.latex.find('\n', section) + 1);
  EXPECT_NE(puma.latex.find("t_{0} &= ", section), std::string::npos);
  EXPECT_NE(
      std::find_if(puma.notes.begin(), puma.notes.end(),
                   [](const std::string& n) { return n.find("mass_matrix") != std::string::npos; }),
      puma.notes.end());
  EXPECT_NE(puma.latex.find("g_{1} &= 0"), std::string::npos);  // gravity stays a closed form
}

TEST(Emit, TheBannersRegenerateCommandWorks) {
  const fs::path dir =
      fs::temp_directory_path() / ("dhgen-test-banner-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "models");
  test::write_text(dir / "models" / "armx.yaml", unbundled_model_text());
  const ProcessResult first =
      run_process({DHGEN_BINARY, "generate", (dir / "models" / "armx.yaml").string(), "-o",
                   (dir / "first").string(), "--quiet"});
  ASSERT_TRUE(first.ok()) << first.describe({});
  const std::string source = test::read_text(dir / "first" / "armx" / "armx.cpp");
  // The command between the backticks of the banner, with OUT a folder of our choosing.
  const std::size_t open = source.find("Regenerate with `"), close = source.find('`', open + 17);
  ASSERT_NE(open, std::string::npos);
  std::vector<std::string> argv = {DHGEN_BINARY};
  std::istringstream words(source.substr(open + 17, close - open - 17));
  for (std::string w; words >> w;) argv.push_back(w == "OUT" ? (dir / "again").string() : w);
  ASSERT_EQ(argv[1], "dhgen");
  argv.erase(argv.begin() + 1);
  ProcessOptions in_model_folder;
  in_model_folder.directory = (dir / "models").string();
  const ProcessResult again = run_process(argv, in_model_folder);
  ASSERT_TRUE(again.ok()) << again.describe(in_model_folder);
  for (const char* file : {"armx/armx.hpp", "armx/armx.cpp"})
    EXPECT_EQ(test::read_text(dir / "again" / file), test::read_text(dir / "first" / file)) << file;
  fs::remove_all(dir);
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
    // Every file, the .tex too, is the same from run to run (each run a process of its own,
    // so GiNaC's hash values, and its order of terms, differ between them).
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
