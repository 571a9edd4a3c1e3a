// The programs saferl hands work to (saferl/io/external.hpp): a string becomes only a gnuplot
// literal, programs start without a shell, and a truncated figure or video is recognised.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <saferl/io/external.hpp>

#include "temp_dir.hpp"

namespace saferl {
namespace {
namespace fs = std::filesystem;

void write(const fs::path& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

// Tests that every byte outside the plain set is an octal escape, and that gnuplot itself reads
// the literal back as the original string (quotes, newlines, backquotes, @, backslashes, UTF-8).
TEST(External, GnuplotStringIsOnlyALiteral) {
  std::string all;
  for (int c = 1; c < 256; ++c) all += static_cast<char>(c);
  const std::string literal = gnuplot_string(all);
  ASSERT_EQ(literal.front(), '"');
  ASSERT_EQ(literal.back(), '"');
  for (std::size_t i = 1; i + 1 < literal.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(literal[i]);
    EXPECT_TRUE(std::isalnum(c) || std::string(" .,_-+/:=()%\\").find(static_cast<char>(c)) != std::string::npos)
        << "byte " << static_cast<int>(c) << " at " << i;
  }
  EXPECT_EQ(gnuplot_string("a'b"), "\"a\\047b\"");
  if (find_program("gnuplot").empty()) GTEST_SKIP() << "gnuplot is not installed";
  const std::string dir = testing::temp_dir("gnuplot-string");
  fs::create_directories(dir);
  const std::string hostile = "it's\n!touch PWNED\n`touch PWNED` @x \\ \"q\" \xc3\xa9";
  write(fs::path(dir) / "p.gp", "set print " + gnuplot_string((fs::path(dir) / "out.txt").string()) + "\nprint " +
                                    gnuplot_string(hostile) + "\n");
  ASSERT_EQ(run_program({"gnuplot", (fs::path(dir) / "p.gp").string()}, (fs::path(dir) / "err.txt").string()), 0);
  std::ifstream in(fs::path(dir) / "out.txt");
  const std::string printed((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(printed, hostile + "\n");
  EXPECT_FALSE(fs::exists(fs::path(dir) / "PWNED"));
  EXPECT_FALSE(fs::exists("PWNED"));
  fs::remove_all(dir);
}

// Tests run_program: arguments reach the program as they are (no shell word splitting or
// expansion), its exit status comes back, and a program that does not exist is named.
TEST(External, ProgramsGetTheirArgumentsWithoutAShell) {
  const std::string dir = testing::temp_dir("run-program");
  fs::create_directories(dir);
  const std::string out = (fs::path(dir) / "out.txt").string();
  EXPECT_EQ(run_program({"printf", "%s|", "a b", "$(echo x)", "'q'"}, out), 0);
  std::ifstream in(out);
  const std::string printed((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(printed, "a b|$(echo x)|'q'|");
  EXPECT_EQ(run_program({"false"}, ""), 1);
  try {
    run_program({"saferl-no-such-program"}, "");
    ADD_FAILURE() << "a missing program started";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot start saferl-no-such-program"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// Tests the format checks on whole files and on the same files cut short or emptied.
TEST(External, TruncatedFilesAreRecognised) {
  const fs::path dir = testing::temp_dir("complete-files");
  fs::create_directories(dir);
  const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + "....IHDR...." + std::string("\0\0\0\0IEND\xae\x42\x60\x82", 12);
  const std::string svg = "<?xml version=\"1.0\"?>\n<svg width=\"1\">\n<g/>\n</svg>\n\n";
  const std::string gif = "GIF89a" + std::string(20, 'x') + ";";
  // ftyp, moov and mdat boxes (sizes big-endian, header included), ending at the file's end
  const auto box = [](const std::string& type, const std::string& body) {
    const std::size_t n = body.size() + 8;
    return std::string{static_cast<char>(n >> 24), static_cast<char>(n >> 16), static_cast<char>(n >> 8),
                       static_cast<char>(n)} + type + body;
  };
  const std::string mp4 = box("ftyp", "isom0000") + box("moov", std::string(30, 'm')) + box("mdat", std::string(50, 'd'));
  for (const auto& [name, whole] : {std::pair<std::string, std::string>{"a.png", png}, {"a.SVG", svg}, {"a.gif", gif},
                                    {"a.mp4", mp4}}) {
    const std::string path = (dir / name).string();
    write(path, whole);
    EXPECT_NO_THROW(check_complete_file(path, "tool")) << name;
    write(path, whole.substr(0, whole.size() - 7));
    EXPECT_THROW(check_complete_file(path, "tool"), std::runtime_error) << name << " cut short";
    write(path, "");
    EXPECT_THROW(check_complete_file(path, "tool"), std::runtime_error) << name << " empty";
  }
  EXPECT_THROW(check_complete_file((dir / "missing.png").string(), "tool"), std::runtime_error);
  EXPECT_THROW(check_complete_file((dir / "a.txt").string(), "tool"), std::invalid_argument);
  // an MP4 without its moov box (ffmpeg writes it last unless +faststart) is not whole
  write(dir / "b.mp4", box("ftyp", "isom0000") + box("mdat", std::string(50, 'd')));
  EXPECT_THROW(check_complete_file((dir / "b.mp4").string(), "tool"), std::runtime_error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace saferl
