// ppm_diff: do two screenshots of the animated figure differ where the skeletons are?
//
//   ppm_diff A.ppm B.ppm MIN_PIXELS X,Y,W,H [X,Y,W,H ...]
//
// A and B are binary PPM (P6, maxval 255) images of the same size, e.g. `pngtopnm shot.png`.
// For each box (the page's skeleton panels, from its data-panels attribute) it counts the pixels
// that are not white in each image ("ink": a drawn skeleton) and the pixels that differ between
// the two. Exit 0 when every box has at least MIN_PIXELS ink pixels in both images and at least
// MIN_PIXELS differing pixels; 1 otherwise; 2 for bad arguments or files. Standard C++ only
// (data_tools/check_viewer.sh builds and runs it for `make viewer-check`).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Image {
  int w = 0, h = 0;
  std::vector<unsigned char> rgb;
  const unsigned char* at(int x, int y) const { return &rgb[3 * (static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x))]; }
};

[[noreturn]] void die(const std::string& msg) {
  std::cerr << "ppm_diff: " << msg << "\n";
  std::exit(2);
}

// The header's next number, skipping blanks and '#' comments.
int header_number(const std::string& b, size_t& i, const std::string& path) {
  for (;;) {
    while (i < b.size() && (b[i] == ' ' || b[i] == '\n' || b[i] == '\r' || b[i] == '\t')) ++i;
    if (i < b.size() && b[i] == '#') {
      while (i < b.size() && b[i] != '\n') ++i;
      continue;
    }
    break;
  }
  long v = 0;
  const size_t start = i;
  while (i < b.size() && b[i] >= '0' && b[i] <= '9' && v < 1000000) v = v * 10 + (b[i++] - '0');
  if (i == start || v <= 0 || v >= 1000000) die(path + ": bad PPM header");
  return static_cast<int>(v);
}

Image read_ppm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) die(path + ": cannot open");
  const std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (b.size() < 2 || b[0] != 'P' || b[1] != '6') die(path + ": not a binary PPM (P6) file");
  size_t i = 2;
  Image img;
  img.w = header_number(b, i, path);
  img.h = header_number(b, i, path);
  if (header_number(b, i, path) != 255) die(path + ": maxval is not 255");
  ++i;  // the single blank after maxval
  const size_t n = 3 * static_cast<size_t>(img.w) * static_cast<size_t>(img.h);
  if (b.size() < i + n) die(path + ": truncated pixel data");
  img.rgb.assign(b.begin() + static_cast<std::ptrdiff_t>(i), b.begin() + static_cast<std::ptrdiff_t>(i + n));
  return img;
}

bool ink(const unsigned char* p) { return p[0] < 200 || p[1] < 200 || p[2] < 200; }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) die("usage: ppm_diff A.ppm B.ppm MIN_PIXELS X,Y,W,H [X,Y,W,H ...]");
  const Image a = read_ppm(argv[1]), b = read_ppm(argv[2]);
  if (a.w != b.w || a.h != b.h) die("the images differ in size");
  // Strict: atol would read a mistyped count as 0, and every box would pass.
  char* end = nullptr;
  const long min_pixels = std::strtol(argv[3], &end, 10);
  if (end == argv[3] || *end != '\0' || min_pixels < 0)
    die(std::string("MIN_PIXELS: expected a count >= 0, got '") + argv[3] + "'");
  bool ok = true;
  for (int k = 4; k < argc; ++k) {
    int x = 0, y = 0, w = 0, h = 0;
    char tail = 0;
    if (std::sscanf(argv[k], "%d,%d,%d,%d%c", &x, &y, &w, &h, &tail) != 4 || w <= 0 || h <= 0 || x < 0 || y < 0 || x + w > a.w ||
        y + h > a.h)
      die(std::string("bad box '") + argv[k] + "' for a " + std::to_string(a.w) + "x" + std::to_string(a.h) + " image");
    long ink_a = 0, ink_b = 0, diff = 0;
    // One pixel inside the box's edge: the panel's border is the same in both.
    for (int yy = y + 1; yy < y + h - 1; ++yy)
      for (int xx = x + 1; xx < x + w - 1; ++xx) {
        const unsigned char *p = a.at(xx, yy), *q = b.at(xx, yy);
        ink_a += ink(p);
        ink_b += ink(q);
        diff += p[0] != q[0] || p[1] != q[1] || p[2] != q[2];
      }
    const bool box_ok = ink_a >= min_pixels && ink_b >= min_pixels && diff >= min_pixels;
    std::cout << "box " << argv[k] << ": drawn pixels " << ink_a << " / " << ink_b << ", differing " << diff << (box_ok ? "  ok" : "  FAIL")
              << "\n";
    ok = ok && box_ok;
  }
  return ok ? 0 : 1;
}
