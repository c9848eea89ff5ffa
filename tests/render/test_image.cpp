#include <gtest/gtest.h>

#include <filesystem>

#include "freeway/render/image.hpp"

using namespace freeway::render;

TEST(Image, PngRoundTripKeepsPixelsAndSize) {
  Image img(7, 5, {10, 20, 30});
  img.set(0, 0, {255, 0, 0});
  img.set(6, 4, {0, 255, 0});
  const auto path = std::filesystem::temp_directory_path() / "freeway-image-test.png";
  write_png(path.string(), img);
  Image back = read_png(path.string());
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.height, 5);
  EXPECT_EQ(back.at(0, 0), (Rgb{255, 0, 0}));
  EXPECT_EQ(back.at(6, 4), (Rgb{0, 255, 0}));
  EXPECT_EQ(back.at(3, 2), (Rgb{10, 20, 30}));
  std::filesystem::remove(path);
}

TEST(Image, FlipRowsSwapsTopAndBottom) {
  Image img(2, 3, {0, 0, 0});
  img.set(1, 0, {1, 2, 3});
  img.flip_rows();
  EXPECT_EQ(img.at(1, 2), (Rgb{1, 2, 3}));
  EXPECT_EQ(img.at(1, 0), (Rgb{0, 0, 0}));
}

TEST(Image, WritingToAMissingFolderFailsWithThePath) {
  Image img(2, 2);
  try {
    write_png("/nonexistent-folder/x.png", img);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-folder/x.png"), std::string::npos);
  }
}
